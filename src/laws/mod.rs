//! Contact laws as plain, stateless Rust functions. The CPU reference calls them; the WGSL in
//! `shaders/laws/` mirrors them with the same names, argument order and equation numbers.
//! The constants they read are the f64 pair constants of [`crate::materials::Pair`].

pub mod adhesion;
pub mod contact;
pub mod history;
pub mod janus;
pub mod normal;
pub mod plane;
pub mod tangential;
pub mod tangential_adhesion;
pub mod timestep;

pub use contact::{contact_force, ContactGeometry, ContactOutput};
pub use history::{pack_history, unpack_history, ContactHistory, PackedHistory};

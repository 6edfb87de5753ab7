//! Contact laws as plain, stateless Rust functions. The CPU reference calls them; the WGSL in
//! `shaders/laws/` mirrors them with the same names, argument order and equation numbers.

pub mod adhesion;
pub mod contact;
pub mod normal;
pub mod pair;
pub mod tangential;
pub mod tangential_adhesion;
pub mod timestep;

pub use contact::{contact_force, ContactGeometry, ContactHistory, ContactOutput};
pub use pair::PairParams;

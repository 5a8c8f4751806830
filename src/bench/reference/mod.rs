//! The validation cases' reference solutions and the error of a run against each, one file per
//! case; conduction.rs holds what the heat-conduction cases share.

mod channel;
mod conduction;
mod couette;
mod hydrostatic;
mod poiseuille;
mod semi_infinite;
mod stefan;
mod wall_contact;

pub use conduction::erfc;
pub use couette::{couette_error, couette_velocity};
pub use hydrostatic::{hydrostatic_profile, HydrostaticProfile};
pub use poiseuille::{poiseuille_error, poiseuille_velocity};
pub use semi_infinite::semi_infinite_error;
pub use stefan::{stefan_error, stefan_exact, stefan_front, stefan_lambda};
pub use wall_contact::{wall_contact_error, WallFrame};

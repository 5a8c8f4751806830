//! Solids: the freezing surrogate.
pub mod freeze;

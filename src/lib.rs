//! smelt: Smoothed Particle Hydrodynamics for melt flow and solidification, on the GPU through
//! wgpu and WGSL compute shaders, from one Rust host.
//!
//! Implemented methods (each file cites its paper):
//! - neighbour search: counting-sort uniform grid (Hoetzlein 2014) with per-step neighbour lists,
//!   `sim::grid`, shaders `grid_*.wgsl`, `prefix_sum.wgsl`
//! - kernel: cubic spline, h = 4R (`shaders/shared/kernel.wgsl`, `cpu::kernel`)
//! - pressure: DFSPH (Bender & Koschier 2017), `sim::pressure::dfsph`, shaders `dfsph_*.wgsl`
//! - boundaries: Akinci et al. 2012 boundary particles, `sim::boundary::akinci2012`; moving
//!   bodies, `sim::boundary::rigid_motion`
//! - viscosity: explicit SPH Laplacian (Monaghan 2005), `sim::viscosity::monaghan2005`;
//!   implicit (Weiler et al. 2018), `sim::viscosity::weiler2018`
//! - heat: enthalpy with Cleary & Monaghan 1999 conduction, explicit or implicit, conducting
//!   walls, heat sources and surface losses (Jeske et al. 2022), `sim::thermal`
//! - the freezing surrogate, `sim::solid::freeze`
//!
//! The step is a schedule of these methods as stages (`sim::schedule`), over one registry of
//! GPU arrays (`sim::fields`), with one driver for the iterative solves (`sim::linear`).
//! Every GPU stage has a scalar CPU reference of the same name in `cpu`, used by the tests.

pub mod bench;
pub mod cpu;
pub mod error;
pub mod gpu;
pub mod output;
pub mod render;
pub mod run;
pub mod scene;
pub mod sim;
pub mod sweep;

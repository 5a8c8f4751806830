//! Surface tension models (`[surface_tension] method = "..."`), adding to `accel` in the
//! `Forces` slot like the viscosity stages. Their coefficient is each fluid material's
//! `surface_tension` (N/m), mapped to the model's own coefficient by its calibration.
pub mod jeske2023;

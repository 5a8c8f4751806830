//! The commands of the `smelt` binary, one file each, and the arguments they share.

pub mod bench;
pub mod check;
pub mod info;
pub mod render;
pub mod run;
pub mod sweep;

use anyhow::Result;
use smelt::gpu::{AdapterChoice, GpuContext};

#[derive(clap::Args, Clone)]
pub struct AdapterArg {
    /// auto: a GPU if there is one, else the software adapter; default from SMELT_ADAPTER.
    #[arg(long, value_enum)]
    adapter: Option<AdapterChoice>,
}

impl AdapterArg {
    /// The choice given, else the environment's.
    pub fn choice(&self) -> Result<AdapterChoice> {
        Ok(match self.adapter {
            Some(c) => c,
            None => AdapterChoice::from_env()?,
        })
    }

    pub fn context(&self) -> Result<GpuContext> {
        Ok(GpuContext::new(self.choice()?)?)
    }
}

/// A finite number above 0 on the command line, in the unit named.
fn positive(s: &str, unit: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("must be finite and above 0 {unit} (got {v})")),
        Err(e) => Err(format!("not a number ({unit}): {e}")),
    }
}

/// A simulated time (s).
pub fn positive_time(s: &str) -> Result<f64, String> {
    positive(s, "s")
}

/// A particle radius (m).
pub fn positive_radius(s: &str) -> Result<f64, String> {
    positive(s, "m")
}

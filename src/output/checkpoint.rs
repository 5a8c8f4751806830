//! Checkpoints: the persistent particle state and the run's counters, so that `--resume`
//! continues exactly where the run stopped. Layout: b"SMELTCK1", u64 length of a JSON header,
//! the header, then the raw arrays pos, vel (16 B each), ids, kappa, kappa_v (4 B each), with
//! heat the enthalpy (4 B each), then with conducting walls the walls' enthalpy (4 B per wall
//! particle, in the walls' fixed order).

use super::write_atomic;
use crate::error::OutputError;
use crate::sim::boundary::akinci2012::ForceMean;
use crate::sim::step::StateArrays;
use serde::{Deserialize, Serialize};
use std::path::Path;

const MAGIC: &[u8; 8] = b"SMELTCK1";

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Header {
    /// Hash of the resolved scene (without end_time), so a changed scene is not resumed.
    pub fingerprint: String,
    pub particles: u32,
    pub step: u64,
    pub time: f64,
    pub dt: f64,
    pub dt_prev: f64,
    pub stats_rows: u64,
    pub probe_rows: u64,
    /// Index of the next output time.
    pub next_output: u64,
    /// Frames written so far: (time, file name).
    pub frames: Vec<(f64, String)>,
    /// Accumulated per-stage GPU milliseconds and wall seconds, for run.json.
    pub stage_ms: std::collections::BTreeMap<String, f64>,
    pub wall_s: f64,
    /// Wall particles whose enthalpy follows the particle data: every boundary particle when
    /// some wall conducts, else 0.
    #[serde(default)]
    pub wall_particles: u32,
    /// The force probes' mean since the last output, so far.
    #[serde(default)]
    pub force_mean: ForceMean,
    /// The reference of the energy check (Simulation::energy_baseline).
    #[serde(default)]
    pub energy_baseline: Option<f64>,
    /// Pressure and divergence iterations summed over the steps so far, for run.json's means
    /// (None in checkpoints written before this field).
    #[serde(default)]
    pub iterations: Option<[u64; 2]>,
}

pub fn write(path: &Path, header: &Header, state: &StateArrays) -> Result<(), OutputError> {
    let json = serde_json::to_vec(header).expect("header serialises");
    let mut bytes = Vec::with_capacity(16 + json.len() + state.pos.len() * 44);
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&(json.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&json);
    bytes.extend_from_slice(bytemuck::cast_slice(&state.pos));
    bytes.extend_from_slice(bytemuck::cast_slice(&state.vel));
    bytes.extend_from_slice(bytemuck::cast_slice(&state.ids));
    bytes.extend_from_slice(bytemuck::cast_slice(&state.kappa));
    bytes.extend_from_slice(bytemuck::cast_slice(&state.kappa_v));
    bytes.extend_from_slice(bytemuck::cast_slice(&state.enthalpy));
    bytes.extend_from_slice(bytemuck::cast_slice(&state.wall_enthalpy));
    write_atomic(path, &bytes)
}

pub fn read(path: &Path) -> Result<(Header, StateArrays), OutputError> {
    let bad = |reason: &str| OutputError::Checkpoint {
        path: path.to_path_buf(),
        reason: reason.into(),
    };
    let bytes = std::fs::read(path).map_err(OutputError::io(path))?;
    if bytes.len() < 16 || &bytes[..8] != MAGIC {
        return Err(bad("not a smelt checkpoint"));
    }
    let len = u64::from_le_bytes(bytes[8..16].try_into().unwrap()) as usize;
    let header: Header = bytes
        .get(16..16 + len)
        .and_then(|h| serde_json::from_slice(h).ok())
        .ok_or_else(|| bad("unreadable header"))?;
    let n = header.particles as usize;
    let walls = header.wall_particles as usize * 4;
    let all = &bytes[16 + len..];
    if all.len() < walls {
        return Err(bad("truncated wall data"));
    }
    let (body, wall_enthalpy) = all.split_at(all.len() - walls);
    // 44 bytes per particle, 48 with heat (the enthalpy)
    if body.len() != n * 44 && body.len() != n * 48 {
        return Err(bad("truncated particle data"));
    }
    let (pos, rest) = body.split_at(n * 16);
    let (vel, rest) = rest.split_at(n * 16);
    let (ids, rest) = rest.split_at(n * 4);
    let (kappa, rest) = rest.split_at(n * 4);
    let (kappa_v, enthalpy) = rest.split_at(n * 4);
    let state = StateArrays {
        pos: bytemuck::pod_collect_to_vec(pos),
        vel: bytemuck::pod_collect_to_vec(vel),
        ids: bytemuck::pod_collect_to_vec(ids),
        kappa: bytemuck::pod_collect_to_vec(kappa),
        kappa_v: bytemuck::pod_collect_to_vec(kappa_v),
        enthalpy: bytemuck::pod_collect_to_vec(enthalpy),
        wall_enthalpy: bytemuck::pod_collect_to_vec(wall_enthalpy),
    };
    Ok((header, state))
}

//! Checkpoints: the persistent particle state and the run's counters, so that `--resume`
//! continues exactly where the run stopped. Layout: b"SMELTCK3", u64 length of a JSON header,
//! the header, then the raw arrays in the header's order (`arrays`: each field marked
//! `checkpoint` in the field registry, by name, entries and stride). The header also holds each
//! stage's host state. A checkpoint whose arrays differ from the scene's is refused with the
//! names that differ; one of an earlier layout (b"SMELTCK1", b"SMELTCK2") is refused too.

use super::write_atomic;
use crate::error::OutputError;
use crate::sim::control::StepCounts;
use crate::sim::readout::{Clock, SavedArray, SavedState};
use serde::{Deserialize, Serialize};
use std::path::Path;

const MAGIC: &[u8; 8] = b"SMELTCK3";
/// Earlier layouts: arrays unnamed (1), no step control (2).
const EARLIER: [&[u8; 8]; 2] = [b"SMELTCK1", b"SMELTCK2"];

/// A checkpointed array as the header names it.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct ArrayHeader {
    pub name: String,
    pub entries: u64,
    /// Bytes per entry.
    pub stride: u64,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Header {
    /// Hash of the resolved scene (without end_time), so a changed scene is not resumed.
    pub fingerprint: String,
    pub particles: u32,
    pub clock: Clock,
    pub stats_rows: u64,
    pub probe_rows: u64,
    /// Index of the next output time.
    pub next_output: u64,
    /// Frames written so far: (time, file name).
    pub frames: Vec<(f64, String)>,
    /// Accumulated per-stage GPU milliseconds and wall seconds, for run.json.
    pub stage_ms: std::collections::BTreeMap<String, f64>,
    pub wall_s: f64,
    /// Pressure and divergence iterations summed over the steps so far, for run.json's means.
    pub iterations: [u64; 2],
    /// What the step control did so far, for run.json.
    pub step_control: StepCounts,
    /// The arrays that follow the header, in order.
    pub arrays: Vec<ArrayHeader>,
    /// Each stage's host state (the force probes' means, the solvers' memory), by method.
    pub stages: std::collections::BTreeMap<String, serde_json::Value>,
}

/// Writes the header (its `arrays` and `stages` from `state`) and the arrays.
pub fn write(path: &Path, header: &Header, state: &SavedState) -> Result<(), OutputError> {
    let header = Header {
        arrays: state
            .arrays
            .iter()
            .map(|a| ArrayHeader {
                name: a.name.clone(),
                entries: a.entries,
                stride: a.stride,
            })
            .collect(),
        stages: state.stages.clone(),
        ..header.clone()
    };
    let json = serde_json::to_vec(&header).expect("header serialises");
    let body: usize = state.arrays.iter().map(|a| a.data.len()).sum();
    let mut bytes = Vec::with_capacity(16 + json.len() + body);
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&(json.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&json);
    for a in &state.arrays {
        bytes.extend_from_slice(&a.data);
    }
    write_atomic(path, &bytes)
}

/// Reads a checkpoint whose arrays must be `expected` (name, entries, stride, in order).
pub fn read(
    path: &Path,
    expected: &[(String, u64, u64)],
) -> Result<(Header, SavedState), OutputError> {
    let bad = |reason: String| OutputError::Checkpoint {
        path: path.to_path_buf(),
        reason,
    };
    let bytes = std::fs::read(path).map_err(OutputError::io(path))?;
    if bytes.len() >= 8 && EARLIER.iter().any(|m| &bytes[..8] == *m) {
        return Err(bad(
            "was written by an earlier smelt (its checkpoints lack the step control's state \
             or the arrays' names); run without --resume"
                .into(),
        ));
    }
    if bytes.len() < 16 || &bytes[..8] != MAGIC {
        return Err(bad("not a smelt checkpoint".into()));
    }
    let len = u64::from_le_bytes(bytes[8..16].try_into().expect("8 bytes")) as usize;
    let header: Header = bytes
        .get(16..16 + len)
        .and_then(|h| serde_json::from_slice(h).ok())
        .ok_or_else(|| bad("unreadable header".into()))?;
    let have: Vec<(String, u64, u64)> = header
        .arrays
        .iter()
        .map(|a| (a.name.clone(), a.entries, a.stride))
        .collect();
    if have != expected {
        let describe = |(n, e, s): &(String, u64, u64)| format!("{n} ({e} x {s} B)");
        let missing: Vec<String> = expected
            .iter()
            .filter(|a| !have.contains(a))
            .map(describe)
            .collect();
        let extra: Vec<String> = have
            .iter()
            .filter(|a| !expected.contains(a))
            .map(describe)
            .collect();
        return Err(bad(format!(
            "holds other arrays than this scene's simulation (it lacks: {}; it has besides: {}); \
             run without --resume",
            if missing.is_empty() {
                "none".into()
            } else {
                missing.join(", ")
            },
            if extra.is_empty() {
                "none".into()
            } else {
                extra.join(", ")
            }
        )));
    }
    let mut offset = 16 + len;
    let mut arrays = Vec::with_capacity(header.arrays.len());
    for a in &header.arrays {
        let size = (a.entries * a.stride) as usize;
        let data = bytes
            .get(offset..offset + size)
            .ok_or_else(|| bad(format!("truncated in the array {}", a.name)))?;
        arrays.push(SavedArray {
            name: a.name.clone(),
            entries: a.entries,
            stride: a.stride,
            data: data.to_vec(),
        });
        offset += size;
    }
    if offset != bytes.len() {
        return Err(bad("has bytes after its last array".into()));
    }
    let state = SavedState {
        arrays,
        stages: header.stages.clone(),
    };
    Ok((header, state))
}

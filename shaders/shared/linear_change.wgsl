// The control block of a solver whose host decides from the largest change of its last two
// iterations (src/sim/linear/stopping.rs `Contraction`), laid out as SolverControl
// (src/sim/linear/mod.rs): change[0] is its `residual` (the last iteration), change[1] its
// `previous` (the one before), as f32 bits (values >= 0 compare as u32). An iteration records
// into the entry `sweep.slot` names; the host clears an entry before the iteration that fills
// it. A stage declares `control: ChangeControl` and `sweep: Sweep`.
struct ChangeControl {
    iterations: u32,
    done: u32,
    change: array<atomic<u32>, 2>,
}

struct Sweep {
    slot: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

// Records |change| >= 0 of one unknown into this iteration's entry.
fn record_change(change: f32) {
    atomicMax(&control.change[sweep.slot], bitcast<u32>(abs(change)));
}

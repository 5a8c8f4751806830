//! The field registry: every GPU array of a simulation, described before anything is allocated
//! (so that the memory estimate, `smelt check` and the adapter's limits are checked first),
//! then allocated in one place. The neighbour sort permutes the `sorted` fields, checkpoints
//! hold the `checkpoint` fields, and frames, probes and pictures read the views, which say how
//! an output quantity follows from the fields. Stages name the fields they add and the views
//! they offer (sim::schedule::Method); they find their buffers by name.

use crate::gpu::{buffers, GpuContext};

/// What a field's entries belong to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Per {
    /// One entry per fluid particle, in the order of the last neighbour sort.
    Fluid,
    /// One entry per boundary particle, in the boundary's grid order.
    Boundary,
    /// Anything else (grid cells, workgroups, bodies).
    Other,
}

/// One GPU array.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Field {
    pub name: &'static str,
    /// The stage it belongs to (memory per stage).
    pub stage: &'static str,
    pub per: Per,
    pub entries: u64,
    /// Bytes per entry.
    pub stride: u64,
    /// Permuted with its particles by their neighbour sort, through a scratch copy (the
    /// fluid's every step, which then holds the state at the step's start; the boundary's
    /// once at setup).
    pub sorted: bool,
    /// Written to checkpoints and restored from them.
    pub checkpoint: bool,
}

impl Field {
    /// A scratch array of `entries` of `stride` bytes.
    pub fn new(
        stage: &'static str,
        name: &'static str,
        per: Per,
        entries: u64,
        stride: u64,
    ) -> Field {
        Field {
            name,
            stage,
            per,
            entries,
            stride,
            sorted: false,
            checkpoint: false,
        }
    }

    /// Sorted with its particles.
    pub fn sorted(self) -> Field {
        Field {
            sorted: true,
            ..self
        }
    }

    /// Sorted with its particles and kept in checkpoints: the state a step starts from.
    pub fn persistent(self) -> Field {
        Field {
            sorted: true,
            checkpoint: true,
            ..self
        }
    }

    /// Kept in checkpoints (an array that is not sorted per step).
    pub fn checkpointed(self) -> Field {
        Field {
            checkpoint: true,
            ..self
        }
    }

    /// Bytes of the array.
    pub fn bytes(&self) -> u64 {
        self.entries * self.stride
    }

    /// Bytes on the GPU, the sort's scratch copy included.
    pub fn allocated(&self) -> u64 {
        self.bytes() * if self.sorted { 2 } else { 1 }
    }
}

/// How an output quantity (a column of the frames, a probe's field, a picture's colour)
/// follows from fields, per particle.
#[derive(Clone, Debug, PartialEq)]
pub enum ViewValue {
    /// The xyz of a 16-byte field (3 components).
    Vector(&'static str),
    /// Component `component` of each entry of a field of `words` 4-byte components.
    Scalar {
        field: &'static str,
        words: u32,
        component: u32,
    },
    /// rho0_i = scale / h_i^dim from the support radius h_i in the w of a 16-byte field:
    /// the geometric volume contraction's rest density, scale = rho0_ref h^dim.
    RestDensity {
        field: &'static str,
        scale: f32,
        dim: u32,
    },
    /// p = (kappa + kappa_v) rho^2 / rho0 from the two DFSPH multipliers and the density.
    Pressure {
        kappa: &'static str,
        kappa_v: &'static str,
        rho: &'static str,
        rest_density: f32,
    },
}

/// A named output quantity of the fluid particles.
#[derive(Clone, Debug, PartialEq)]
pub struct View {
    pub name: &'static str,
    pub value: ViewValue,
}

impl View {
    /// Values per particle: 3 for a vector, else 1.
    pub fn components(&self) -> usize {
        match self.value {
            ViewValue::Vector(_) => 3,
            _ => 1,
        }
    }

    /// The fields it reads.
    pub fn reads(&self) -> Vec<&'static str> {
        match &self.value {
            ViewValue::Vector(f)
            | ViewValue::Scalar { field: f, .. }
            | ViewValue::RestDensity { field: f, .. } => vec![f],
            ViewValue::Pressure {
                kappa,
                kappa_v,
                rho,
                ..
            } => vec![kappa, kappa_v, rho],
        }
    }

    /// Its values at slot `slot`, from the fields it reads (as f32 words, in `reads` order).
    pub fn evaluate(&self, words: &[&[f32]], slot: usize, out: &mut Vec<f32>) {
        match &self.value {
            ViewValue::Vector(_) => out.extend_from_slice(&words[0][4 * slot..4 * slot + 3]),
            ViewValue::Scalar {
                words: per,
                component,
                ..
            } => out.push(words[0][(*per * slot as u32 + *component) as usize]),
            ViewValue::RestDensity { scale, dim, .. } => {
                out.push(scale / words[0][4 * slot + 3].powi(*dim as i32))
            }
            ViewValue::Pressure { rest_density, .. } => {
                let (k, kv, rho) = (words[0][slot], words[1][slot], words[2][slot]);
                out.push((k + kv) * rho * rho / rest_density);
            }
        }
    }
}

/// Every field of a simulation, allocated zero-filled.
pub struct Fields {
    list: Vec<Allocated>,
}

struct Allocated {
    field: Field,
    main: wgpu::Buffer,
    scratch: Option<wgpu::Buffer>,
}

impl Fields {
    /// Allocates every field (names are unique: a repeated one is a programming error).
    pub fn allocate(ctx: &GpuContext, fields: &[Field]) -> Fields {
        let mut list: Vec<Allocated> = Vec::with_capacity(fields.len());
        for f in fields {
            assert!(
                list.iter().all(|a| a.field.name != f.name),
                "field `{}` registered twice",
                f.name
            );
            list.push(Allocated {
                field: f.clone(),
                main: buffers::storage_zeroed(ctx, f.name, f.bytes()),
                scratch: f.sorted.then(|| {
                    buffers::storage_zeroed(ctx, &format!("{} (sorted)", f.name), f.bytes())
                }),
            });
        }
        Fields { list }
    }

    fn find(&self, name: &str) -> &Allocated {
        self.list
            .iter()
            .find(|a| a.field.name == name)
            .unwrap_or_else(|| panic!("no field `{name}` in this simulation"))
    }

    /// Whether the simulation has a field of this name.
    pub fn has(&self, name: &str) -> bool {
        self.list.iter().any(|a| a.field.name == name)
    }

    /// The buffer of a field.
    pub fn buffer(&self, name: &str) -> &wgpu::Buffer {
        &self.find(name).main
    }

    /// The sort's scratch copy of a sorted field: after a sort, the order (and values) of the
    /// step's start.
    pub fn scratch(&self, name: &str) -> &wgpu::Buffer {
        self.find(name)
            .scratch
            .as_ref()
            .unwrap_or_else(|| panic!("field `{name}` is not sorted"))
    }

    pub fn field(&self, name: &str) -> &Field {
        &self.find(name).field
    }

    /// The fields with their buffers and scratch copies, in registration order.
    pub fn iter(&self) -> impl Iterator<Item = (&Field, &wgpu::Buffer, Option<&wgpu::Buffer>)> {
        self.list
            .iter()
            .map(|a| (&a.field, &a.main, a.scratch.as_ref()))
    }
}

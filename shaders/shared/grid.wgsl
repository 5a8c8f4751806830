//! include params
// Uniform neighbour grid (Hoetzlein 2014 counting sort). Keep in sync with src/cpu/neighbours.rs.
// Cells are numbered x fastest, so the three cells x-1..x+1 of one (y, z) row are contiguous in
// the sorted particle order: cell_start[c] .. cell_start[c + 1] holds the particles of cell c.

// Axis a (0..2) is periodic: its cells wrap around (there are at least three).
fn periodic_axis(a: u32) -> bool {
    return (params.periodic & (1u << a)) != 0u;
}

fn cell_coord(p: vec3<f32>) -> vec3<i32> {
    let c = vec3<i32>(floor((p - params.grid_min.xyz) / params.cell.xyz));
    return clamp(c, vec3<i32>(0), vec3<i32>(params.grid_dims.xyz) - vec3<i32>(1));
}

fn cell_index(c: vec3<i32>) -> u32 {
    let d = params.grid_dims;
    return u32(c.x) + d.x * (u32(c.y) + d.y * u32(c.z));
}

// The cells c - 1 .. c + 1 along axis a: clamped to the grid, or unclamped along a periodic
// axis (`wrapped` maps them into it).
fn neighbour_range(c: i32, a: u32) -> vec2<i32> {
    if (periodic_axis(a)) {
        return vec2<i32>(c - 1, c + 1);
    }
    return vec2<i32>(max(c - 1, 0), min(c + 1, i32(params.grid_dims[a]) - 1));
}

fn wrapped(c: i32, a: u32) -> i32 {
    let n = i32(params.grid_dims[a]);
    return (c + n) % n;
}

// The cell rows around x: the runs of cells x-1..x+1 that are contiguous in cell order (one,
// or two where a periodic x wraps) for each y-1..y+1 and z-1..z+1 (clamped, or wrapped along
// a periodic axis), z outermost:
//   var rows = cell_rows(x);
//   while (next_row(&rows)) { ... cells rows.first .. rows.end (exclusive) ... }
// A particle's cell run is cell_start[rows.first] .. cell_start[rows.end].
struct CellRows {
    // the cell range of the current run
    first: u32,
    end: u32,
    // the x runs of a row (the second empty, x > y, unless x wraps), the y and z ranges, the
    // next (y, z) and which run of its row comes next
    span: vec2<i32>,
    span2: vec2<i32>,
    ys: vec2<i32>,
    zs: vec2<i32>,
    y: i32,
    z: i32,
    second: bool,
}

fn cell_rows(x: vec3<f32>) -> CellRows {
    let c = cell_coord(x);
    var span = neighbour_range(c.x, 0u);
    var span2 = vec2<i32>(1, 0);
    let nx = i32(params.grid_dims.x);
    if (span.x < 0) {
        span2 = vec2<i32>(nx - 1, nx - 1);
        span.x = 0;
    } else if (span.y >= nx) {
        span2 = vec2<i32>(0, 0);
        span.y = nx - 1;
    }
    let ys = neighbour_range(c.y, 1u);
    var zs = vec2<i32>(0, 0);
    if (params.dim == 3u) {
        zs = neighbour_range(c.z, 2u);
    }
    return CellRows(0u, 0u, span, span2, ys, zs, ys.x, zs.x, false);
}

fn next_row(r: ptr<function, CellRows>) -> bool {
    if ((*r).z > (*r).zs.y) {
        return false;
    }
    let y = wrapped((*r).y, 1u);
    let z = wrapped((*r).z, 2u);
    let run = select((*r).span, (*r).span2, (*r).second);
    (*r).first = cell_index(vec3<i32>(run.x, y, z));
    (*r).end = cell_index(vec3<i32>(run.y, y, z)) + 1u;
    if (!(*r).second && (*r).span2.x <= (*r).span2.y) {
        (*r).second = true;
        return true;
    }
    (*r).second = false;
    if ((*r).y < (*r).ys.y) {
        (*r).y = (*r).y + 1;
    } else {
        (*r).y = (*r).ys.x;
        (*r).z = (*r).z + 1;
    }
    return true;
}

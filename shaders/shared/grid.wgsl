//! include params
// Uniform neighbour grid (Hoetzlein 2014 counting sort). Keep in sync with src/cpu/neighbours.rs.
// Cells are numbered x fastest, so the three cells x-1..x+1 of one (y, z) row are contiguous in
// the sorted particle order: cell_start[c] .. cell_start[c + 1] holds the particles of cell c.

fn cell_coord(p: vec3<f32>) -> vec3<i32> {
    let c = vec3<i32>(floor((p - params.grid_min.xyz) / params.cell_size));
    return clamp(c, vec3<i32>(0), vec3<i32>(params.grid_dims.xyz) - vec3<i32>(1));
}

fn cell_index(c: vec3<i32>) -> u32 {
    let d = params.grid_dims;
    return u32(c.x) + d.x * (u32(c.y) + d.y * u32(c.z));
}

// Index range [x0, x1] of the cell row around c.x, clamped to the grid.
fn row_span(c: vec3<i32>) -> vec2<i32> {
    return vec2<i32>(max(c.x - 1, 0), min(c.x + 1, i32(params.grid_dims.x) - 1));
}

// Rows y-1..y+1 around c, clamped.
fn rows_y(c: vec3<i32>) -> vec2<i32> {
    return vec2<i32>(max(c.y - 1, 0), min(c.y + 1, i32(params.grid_dims.y) - 1));
}

// Layers z-1..z+1 around c, clamped; a single layer in 2D.
fn rows_z(c: vec3<i32>) -> vec2<i32> {
    if (params.dim == 2u) {
        return vec2<i32>(0, 0);
    }
    return vec2<i32>(max(c.z - 1, 0), min(c.z + 1, i32(params.grid_dims.z) - 1));
}

// The cell rows around x: the 3^(d-1) contiguous runs of cells x-1..x+1 (clamped to the grid)
// for each y-1..y+1 and z-1..z+1, z outermost:
//   var rows = cell_rows(x);
//   while (next_row(&rows)) { ... cells rows.first .. rows.end (exclusive) ... }
// A particle's cell run is cell_start[rows.first] .. cell_start[rows.end].
struct CellRows {
    // the cell range of the current row
    first: u32,
    end: u32,
    // the row's x span, the y and z ranges, and the next (y, z)
    span: vec2<i32>,
    ys: vec2<i32>,
    zs: vec2<i32>,
    y: i32,
    z: i32,
}

fn cell_rows(x: vec3<f32>) -> CellRows {
    let c = cell_coord(x);
    let ys = rows_y(c);
    let zs = rows_z(c);
    return CellRows(0u, 0u, row_span(c), ys, zs, ys.x, zs.x);
}

fn next_row(r: ptr<function, CellRows>) -> bool {
    if ((*r).z > (*r).zs.y) {
        return false;
    }
    let y = (*r).y;
    let z = (*r).z;
    (*r).first = cell_index(vec3<i32>((*r).span.x, y, z));
    (*r).end = cell_index(vec3<i32>((*r).span.y, y, z)) + 1u;
    if (y < (*r).ys.y) {
        (*r).y = y + 1;
    } else {
        (*r).y = (*r).ys.x;
        (*r).z = z + 1;
    }
    return true;
}

//! Brute-force neighbour sets, the reference for the GPU grid (shaders/grid_neighbours.wgsl):
//! j is a neighbour of i when |x_i - x_j|^2 < h^2 (f32, as on the GPU), j != i.

/// Sorted neighbour indices of every point among `others` (pass `same = true` to skip i == j).
pub fn brute_force(points: &[[f32; 3]], others: &[[f32; 3]], h: f32, same: bool) -> Vec<Vec<u32>> {
    let h2 = h * h;
    points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            others
                .iter()
                .enumerate()
                .filter(|(j, q)| {
                    let d = [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
                    !(same && *j == i) && d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < h2
                })
                .map(|(j, _)| j as u32)
                .collect()
        })
        .collect()
}

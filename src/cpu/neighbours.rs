//! Brute-force neighbour sets, the reference for the GPU grid (shaders/grid_neighbours.wgsl):
//! j is a neighbour of i when |x_i - x_j|^2 < h^2 (f32, as on the GPU), j != i; along a
//! periodic axis of length p the nearest image's distance (shared/particles.wgsl
//! `separation`).

/// Sorted neighbour indices of every point among `others` (pass `same = true` to skip i == j),
/// `period` the domain's length along each periodic axis (0 along the others).
pub fn brute_force(
    points: &[[f32; 3]],
    others: &[[f32; 3]],
    h: f32,
    same: bool,
    period: [f32; 3],
) -> Vec<Vec<u32>> {
    let h2 = h * h;
    let image = |d: f32, p: f32| {
        if p > 0.0 {
            d - p * (d / p).round_ties_even()
        } else {
            d
        }
    };
    points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            others
                .iter()
                .enumerate()
                .filter(|(j, q)| {
                    let d: [f32; 3] = std::array::from_fn(|a| image(p[a] - q[a], period[a]));
                    !(same && *j == i) && d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < h2
                })
                .map(|(j, _)| j as u32)
                .collect()
        })
        .collect()
}

// The pair term of heat conduction (Cleary & Monaghan 1999, J. Comput. Phys. 148), shared by the
// explicit update (enthalpy_conduction.wgsl) and the implicit solve (enthalpy_implicit.wgsl):
// (div lambda grad T)_i = sum_j V_j K_ij w_ij (T_j - T_i), K_ij = 4 l_i l_j / (l_i + l_j) the
// harmonic mean doubled, w_ij = -(x_ij . grad W_ij) / (|x_ij|^2 + 0.01 h^2) >= 0.
// Needs shared/thermal.wgsl. Keep in step with src/cpu/enthalpy.rs.
fn conduction_weight(kr: Kernel, x: vec3<f32>) -> f32 {
    let r2 = dot(x, x);
    return -dot(x, kernel_grad(kr, x, sqrt(r2))) / (r2 + 0.01 * params.h * params.h);
}

fn conduction_pair(li: f32, lj: f32) -> f32 {
    return 4.0 * li * lj / (li + lj);
}

// The pair conductivity K of a particle of conductivity li with a wall particle: the doubled
// harmonic mean with a conducting wall's own conductivity; 2 li with a held wall.
fn wall_pair(li: f32, wall: vec4<f32>) -> f32 {
    if (wall_conducts(wall.w)) {
        return conduction_pair(li, wall.y);
    }
    return 2.0 * li;
}

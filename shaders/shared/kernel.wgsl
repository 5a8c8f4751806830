// Cubic spline kernel with compact support h (Koschier et al. 2019, SPH tutorial, eq. 4;
// the form SPlisHSPlasH uses). Keep in sync with src/cpu/kernel.rs.
// 3D: k = 8 / (pi h^3); 2D: k = 40 / (7 pi h^2); q = r / h.
// W = k (6q^3 - 6q^2 + 1) for q <= 1/2, 2k (1 - q)^3 for q <= 1, else 0.

const PI: f32 = 3.14159265358979;

struct Kernel {
    h: f32,
    inv_h: f32,
    k: f32,
}

fn kernel_for(h: f32, dim: u32) -> Kernel {
    var k: f32;
    if (dim == 3u) {
        k = 8.0 / (PI * h * h * h);
    } else {
        k = 40.0 / (7.0 * PI * h * h);
    }
    return Kernel(h, 1.0 / h, k);
}

// Both functions are free of branches: llvmpipe runs a branch that differs between the
// invocations of a SIMD vector as masked code for both sides anyway.
fn kernel_w(kr: Kernel, r: f32) -> f32 {
    let q = r * kr.inv_h;
    let a = 1.0 - q;
    let w = select(2.0 * kr.k * a * a * a, kr.k * (6.0 * q * q * (q - 1.0) + 1.0), q <= 0.5);
    return select(0.0, w, q <= 1.0);
}

// Gradient with respect to x_i of W(x_i - x_j); x = x_i - x_j, r = |x|.
fn kernel_grad(kr: Kernel, x: vec3<f32>, r: f32) -> vec3<f32> {
    let q = r * kr.inv_h;
    let a = 1.0 - q;
    let g = select(-a * a, q * (3.0 * q - 2.0), q <= 0.5);
    // where the gradient is 0 the factor is selected away before it multiplies x
    return x * select(0.0, 6.0 * kr.k * kr.inv_h * g / r, (q <= 1.0) & (r > 1.0e-9));
}

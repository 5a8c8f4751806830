//! Simpson's rule, for the surface tension calibrations' kernel moments.

/// The integral of `f` over [a, b] by Simpson's rule on 2000 intervals (exact for cubics;
/// integrate a kernel piece by piece across its kinks).
pub fn simpson(a: f64, b: f64, f: &dyn Fn(f64) -> f64) -> f64 {
    let n = 2000;
    let dx = (b - a) / n as f64;
    let mut sum = f(a) + f(b);
    for k in 1..n {
        sum += f(a + k as f64 * dx) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * dx / 3.0
}

#[cfg(test)]
mod tests {
    #[test]
    fn simpson_is_exact_for_a_cubic() {
        let f = |x: f64| 4.0 * x * x * x - x + 2.0;
        // x^4 - x^2 / 2 + 2 x over [-1, 2]: 16 - 2 + 4 - (1 - 0.5 - 2)
        assert!((super::simpson(-1.0, 2.0, &f) - 19.5).abs() < 1e-9);
    }
}

//! What the channel flows (Poiseuille, Couette) share: the gap between the plates, taken from
//! the case's first fluid body, and the velocity's relative L2 error over a transient.

use crate::scene::Setup;
use crate::sim::FrameData;

/// A channel case: the lower plate at y0 (m), the gap L (m) and the fluid's nu (m^2/s).
pub struct Channel {
    pub y0: f64,
    pub gap: f64,
    pub nu: f64,
}

impl Channel {
    /// From the case: its gap as the first fluid body, a box, of constant viscosity.
    pub fn of(setup: &Setup) -> Result<Channel, String> {
        let Some(crate::scene::FluidShape::Box { min, max }) =
            setup.scene.fluids.first().map(|b| &b.shape)
        else {
            return Err("the case needs its gap as the first fluid body, a box".into());
        };
        let material = &setup.scene.materials[&setup.scene.fluids[0].material];
        let crate::scene::Property::Constant(mu) = material.viscosity else {
            return Err("the case needs a constant viscosity".into());
        };
        Ok(Channel {
            y0: min[1],
            gap: max[1] - min[1],
            nu: mu / setup.rest_density,
        })
    }

    /// The relative L2 error of u_x over the transient, sqrt(sum (u - u_exact)^2 / sum
    /// u_exact^2) over every particle of every frame after t = 0 (frames as (time, frame) with
    /// velocities), u_exact(y - y0, t).
    pub fn transient_l2(
        &self,
        frames: &[(f64, FrameData)],
        exact: impl Fn(f64, f64) -> f64,
    ) -> Result<f64, String> {
        let (mut num, mut den) = (0.0, 0.0);
        for (t, frame) in frames.iter().filter(|(t, _)| *t > 0.0) {
            let v = frame.values("velocity");
            for (k, p) in frame.pos.iter().enumerate() {
                let want = exact(p[1] as f64 - self.y0, *t);
                num += (v[3 * k] as f64 - want).powi(2);
                den += want * want;
            }
        }
        if den == 0.0 {
            return Err("no frame after the start".into());
        }
        Ok((num / den).sqrt())
    }
}

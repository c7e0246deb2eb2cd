//! The checks that relate several of the body's constants, the damping bound among them
//! (docs/model.md section 1). Apart from model.rs so that the constants do not depend on the
//! inertia computation that uses them.

use super::inertia;
use super::model::BipedModel;

impl BipedModel {
    /// Checks that relate several constants.
    pub fn validate(&self) -> Result<(), String> {
        let n = self.network_dt / self.dt;
        if (n - n.round()).abs() > 1e-6 || n.round() < 1.0 {
            return Err(format!(
                "network_dt ({}) must be a whole number of physics steps dt ({})",
                self.network_dt, self.dt
            ));
        }
        if self.hip_min >= self.hip_max || self.knee_min >= self.knee_max {
            return Err("joint stops: hip_min_deg < hip_max_deg and knee_min_deg < knee_max_deg are required".into());
        }
        if self.thigh_com > self.thigh_length || self.shank_com > self.shank_length {
            return Err("thigh_com / shank_com must lie within the segment's length".into());
        }
        // the explicit step's damping bound (docs/model.md section 1, the damping bound)
        let worst = self.hip_damping.max(self.knee_damping);
        if worst > 0.0 {
            let bound = inertia::inertia_bound(self);
            for (name, c) in [
                ("hip_damping", self.hip_damping),
                ("knee_damping", self.knee_damping),
            ] {
                if c > bound.c_max {
                    return Err(format!(
                        "`{name}` = {c} N m s/rad is above the damping bound c_max = {} N m s/rad of this body at dt = {} s (I_min / dt rounded down to {} significant digits, I_min = {:.4} kg m^2): the explicit step would make the joint ring; use at most {} (docs/model.md section 1, the damping bound)",
                        bound.c_max, self.dt, inertia::SIGNIFICANT_DIGITS, bound.i_min, bound.c_max
                    ));
                }
            }
        }
        Ok(())
    }
}

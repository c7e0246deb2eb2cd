//! One network step of a trial (docs/model.md section 4): read the foot contact sensors, update the network,
//! map the motor outputs to rest angles, run the physics substeps.

use crate::biped::model::BipedModel;
use crate::biped::{self, BipedLanes, Consts};
use crate::lane::Lane;
use crate::math::SinCos;
use crate::nets;
use crate::nets::layout::Layout;

/// Everything constant during a trial, splatted into lanes.
#[derive(Clone, Copy, Debug)]
pub struct TrialModel<L> {
    pub body: Consts<L>,
    pub substeps: usize, // physics substeps per network step
    pub dt: f64,         // s, physics substep
    motor_low: [L; 4],   // rad, rest angle at the bottom of the output range
    motor_span: [L; 4],  // rad, top minus bottom
    output_low: L,       // bottom of the network's nominal output range
    output_inv_span: L,  // 1 / (top - bottom)
}

impl<L: Lane> TrialModel<L> {
    pub fn new(m: &BipedModel, output_range: (f64, f64)) -> Self {
        let lows = [
            m.hip_motor_min,
            m.hip_motor_min,
            m.knee_motor_min,
            m.knee_motor_min,
        ];
        let highs = [
            m.hip_motor_max,
            m.hip_motor_max,
            m.knee_motor_max,
            m.knee_motor_max,
        ];
        TrialModel {
            body: Consts::new(m, true),
            substeps: m.substeps(),
            dt: m.dt,
            motor_low: lows.map(L::splat),
            motor_span: std::array::from_fn(|k| L::splat(highs[k] - lows[k])),
            output_low: L::splat(output_range.0),
            output_inv_span: L::splat(1.0 / (output_range.1 - output_range.0)),
        }
    }

    /// Motor outputs -> rest angles [hip l, hip r, knee l, knee r]: linear over the nominal
    /// output range, outputs outside it clamped (docs/model.md section 4).
    #[inline(always)]
    pub fn rest_angles(&self, out: [L; 4]) -> [L; 4] {
        std::array::from_fn(|k| {
            let frac =
                ((out[k] - self.output_low) * self.output_inv_span).clamp(L::zero(), L::one());
            self.motor_low[k] + frac * self.motor_span[k]
        })
    }
}

/// Contact sensors [left, right]: 1 while the foot penetrates the ground, else 0.
#[inline(always)]
pub fn contact_sensors<L: SinCos>(m: &TrialModel<L>, body: &BipedLanes<L>) -> [L; 2] {
    let k = biped::kinematics(&m.body, body);
    k.foot_z.map(|z| L::from_mask(z.lt(L::zero())))
}

/// Advance one chunk by one network step.
#[inline(always)]
pub fn network_step<L: SinCos>(
    m: &TrialModel<L>,
    lay: &Layout,
    body: &mut BipedLanes<L>,
    net: &mut [L],
) {
    let contact = contact_sensors(m, body);
    let out = nets::step(lay, net, contact);
    body.rest = m.rest_angles(out);
    biped::substeps(&m.body, body, m.substeps);
}

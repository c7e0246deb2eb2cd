//! Where each network quantity lives in a chunk's flat block of lane vectors. One layout per
//! (family, node count); arrays a family does not use are absent (`NONE`). Parameters come
//! first, then the per-trial state, which [`Layout::reset`] clears at the start of a trial.

use crate::lane::Lane;

/// Largest supported node count (stack scratch arrays in the kernels have this size).
pub const MAX_NODES: usize = 32;
/// Offset of an array the family does not have.
pub const NONE: usize = usize::MAX;

/// The network families of docs/model.md section 3, one kernel each.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Family {
    /// 1R, 2R: eq. 2.
    Ctrnn,
    /// 3R (gas = false), 4R (gas = true): eqs. 5-13.
    Pnn { gas: bool },
    /// 5R: eq. 14.
    CtrnnPnn,
    /// 6R, 7R, 10I, 11I, 12I (leaky = false, gas = true); 8R, 13I (leaky, no gas);
    /// 9R, 14I (leaky, gas): eqs. 15-22.
    GasNet { leaky: bool, gas: bool },
}

/// What each family has, in one place: every method matches every variant (no wildcard), so
/// a new family does not compile until it says.
impl Family {
    /// Gases are emitted and modulate (4R's learning, the GasNets' gains).
    pub fn has_gas(self) -> bool {
        match self {
            Family::Pnn { gas } | Family::GasNet { gas, .. } => gas,
            Family::Ctrnn | Family::CtrnnPnn => false,
        }
    }
    /// Weights adapt during a trial.
    pub fn is_plastic(self) -> bool {
        match self {
            Family::Pnn { .. } | Family::CtrnnPnn => true,
            Family::Ctrnn | Family::GasNet { .. } => false,
        }
    }
    /// Nodes have a time constant (a leak).
    pub fn has_tau(self) -> bool {
        match self {
            Family::Ctrnn | Family::CtrnnPnn => true,
            Family::GasNet { leaky, .. } => leaky,
            Family::Pnn { .. } => false,
        }
    }
    /// A GasNet network (eqs. 15-22), hybrids included.
    pub fn is_gasnet_family(self) -> bool {
        match self {
            Family::GasNet { .. } => true,
            Family::Ctrnn | Family::CtrnnPnn | Family::Pnn { .. } => false,
        }
    }
    /// The plastic networks of eqs. 5-13 (3R, 4R), with a sign gene per node.
    pub fn is_pnn(self) -> bool {
        match self {
            Family::Pnn { .. } => true,
            Family::Ctrnn | Family::CtrnnPnn | Family::GasNet { .. } => false,
        }
    }
    /// Every evaluation draws fresh initial weights from its key (3R, 4R: docs/model.md
    /// section 4); other families' trials depend on the genome alone.
    pub fn draws_fresh_weights(self) -> bool {
        match self {
            Family::Pnn { .. } => true,
            Family::Ctrnn | Family::CtrnnPnn | Family::GasNet { .. } => false,
        }
    }
}

/// Which foot's contact sensor feeds a node (docs/model.md section 4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sensor {
    None,
    Left,
    Right,
}

/// Form of the GasNet input term (docs/model.md section 3 step 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GasNetInput {
    /// tanh(k sum_j w_ji sigma(y_j + I_i) + b), eq. 15 as the paper writes it.
    Paper,
    /// tanh(k (sum_j w_ji y_j + I_i) + b), Husbands et al. 1998.
    Original,
    /// tanh(k sum_j w_ji sigma(y_j + I_j) + b): eq. 15 with its index read as a typo (the
    /// sensor input of the sending node j).
    SourceInput,
}

#[derive(Clone, Debug)]
pub struct Layout {
    pub n: usize,
    pub family: Family,
    pub gasnet_input: GasNetInput,
    /// PNN presynaptic activity x = y_j (true) instead of min(1, y_j) (false, the default).
    pub raw_presynaptic: bool,
    pub sensor: [Sensor; MAX_NODES], // per node
    pub motor_nodes: [usize; 4],     // 0-based: left hip, right hip, left knee, right knee
    // --- parameters (per genome, fixed during a trial) ---
    pub w: usize, // [N*N] at j*N+i: weight j -> i (CTRNN weight; GasNet connection 0/+-1; 5R sign(w0)*4)
    pub theta: usize, // [N] CTRNN bias theta_i, GasNet bias b_i
    pub inv_tau: usize, // [N] 1/tau_i, 1/steps
    pub sign: usize, // [N] PNN sign s_j of node j's outgoing synapses (+-1)
    pub rule_post: usize, // [N] 1 if node i's incoming synapses use the postsynaptic rule
    pub rule_pre: usize, // [N] 1 for the presynaptic rule
    pub rule_cov: usize, // [N] 1 for the covariance rule (all three 0: plain Hebb)
    pub eta: usize, // [N] learning rate of node i's incoming synapses
    pub gain0: usize, // [N] GasNet gain index p0_i (0..12, as a float)
    pub falloff: usize, // [N*N] at j*N+i: e^(-2 d_ji / r_j) if d_ji < r_j and j != i, else 0
    pub gas1: usize, // [N] 1 if node j emits gas 1, 0 if gas 2
    pub trig_elec: usize, // [N] 1 if node j emits while its output > 0.5
    pub trig_gas1: usize, // [N] 1 if node j emits while gas 1 at j > 0.1
    pub trig_gas2: usize, // [N] 1 if node j emits while gas 2 at j > 0.1
    pub inv_s: usize, // [N] 1/s_j, 1/steps (build-up and decay rate)
    pub plastic0: usize, // [N*N] initial plastic weights (3R/4R: w_ji; 5R: m_ji)
    // --- state (cleared at the start of every trial) ---
    pub state_start: usize,
    pub y: usize,        // [N] node state y_i
    pub plastic: usize,  // [N*N] current plastic weights
    pub emitting: usize, // [N] 1 while node j emits
    pub t_on: usize,     // [N] network step at which emission last switched on (t_e)
    pub t_off: usize,    // [N] network step at which emission last switched off (t_s)
    pub c1: usize,       // [N] gas 1 concentration at node i, this step
    pub c2: usize,       // [N] gas 2 concentration at node i, this step
    pub time: usize,     // [1] network steps since the start of the trial
    pub stride: usize,   // lane vectors per chunk
}

impl Layout {
    pub fn new(
        family: Family,
        n: usize,
        sensor: [Sensor; MAX_NODES],
        gasnet_input: GasNetInput,
    ) -> Layout {
        assert!(
            (13..=MAX_NODES).contains(&n),
            "networks need 13..=32 nodes (motor node 13)"
        );
        let mut next = 0usize;
        let mut take = |present: bool, len: usize| {
            if present {
                next += len;
                next - len
            } else {
                NONE
            }
        };
        let nn = n * n;
        let gas = family.has_gas();
        let pnn = matches!(family, Family::Pnn { .. });
        let plastic = family.is_plastic();
        let gasnet = matches!(family, Family::GasNet { .. });
        let w = take(!pnn, nn);
        let theta = take(!pnn, n);
        let inv_tau = take(family.has_tau(), n);
        let sign = take(pnn, n);
        let rule_post = take(plastic, n);
        let rule_pre = take(plastic, n);
        let rule_cov = take(plastic, n);
        let eta = take(plastic, n);
        let gain0 = take(gasnet, n);
        let falloff = take(gas, nn);
        let gas1 = take(gas, n);
        let trig_elec = take(gas, n);
        let trig_gas1 = take(gas, n);
        let trig_gas2 = take(gas, n);
        let inv_s = take(gas, n);
        let plastic0 = take(plastic, nn);
        let state_start = take(true, 0);
        let y = take(true, n);
        let plastic_state = take(plastic, nn);
        let emitting = take(gas, n);
        let t_on = take(gas, n);
        let t_off = take(gas, n);
        let c1 = take(gas, n);
        let c2 = take(gas, n);
        let time = take(true, 1);
        Layout {
            n,
            family,
            gasnet_input,
            raw_presynaptic: false,
            sensor,
            motor_nodes: [0, 4, 8, 12],
            w,
            theta,
            inv_tau,
            sign,
            rule_post,
            rule_pre,
            rule_cov,
            eta,
            gain0,
            falloff,
            gas1,
            trig_elec,
            trig_gas1,
            trig_gas2,
            inv_s,
            plastic0,
            state_start,
            y,
            plastic: plastic_state,
            emitting,
            t_on,
            t_off,
            c1,
            c2,
            time,
            stride: next,
        }
    }

    /// The same layout with the PNN presynaptic activity read raw (x = y_j, up to 2 at a
    /// sensor node) or clamped (x = min(1, y_j)).
    pub fn with_raw_presynaptic(mut self, raw: bool) -> Layout {
        self.raw_presynaptic = raw;
        self
    }

    /// Start a trial: every state at 0 (docs/model.md section 3), plastic weights at their initial values.
    pub fn reset<L: Lane>(&self, blk: &mut [L]) {
        for v in &mut blk[self.state_start..self.stride] {
            *v = L::zero();
        }
        if self.plastic != NONE {
            let nn = self.n * self.n;
            blk.copy_within(self.plastic0..self.plastic0 + nn, self.plastic);
        }
    }

    /// Output range of the motor nodes: (low, high) of the nominal range.
    pub fn output_range(&self) -> (f64, f64) {
        match self.family {
            Family::GasNet { .. } => (-1.0, 1.0),
            Family::Ctrnn | Family::CtrnnPnn | Family::Pnn { .. } => (0.0, 1.0),
        }
    }
}

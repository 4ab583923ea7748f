//! What the runtime needs of an arm: the newest measured state, a torque command, and handing
//! control back to the arm's own hold (on the Gen3: its brakes / high-level servoing).

/// One measured state packet.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotState {
    /// The arm's packet sequence number (increases by one per packet it sends).
    pub seq: u64,
    /// The arm's timestamp [s].
    pub t: f64,
    /// q [rad].
    pub q: Vec<f64>,
    /// q̇ [rad/s].
    pub q_dot: Vec<f64>,
    /// The measured joint torque [N·m].
    pub tau: Vec<f64>,
}

impl RobotState {
    pub fn new(n: usize) -> RobotState {
        RobotState {
            seq: 0,
            t: 0.0,
            q: vec![0.0; n],
            q_dot: vec![0.0; n],
            tau: vec![0.0; n],
        }
    }

    /// Copies `other` in place (no allocation; the derived `clone_from` would allocate).
    pub fn copy_from(&mut self, other: &RobotState) {
        self.seq = other.seq;
        self.t = other.t;
        self.q.copy_from_slice(&other.q);
        self.q_dot.copy_from_slice(&other.q_dot);
        self.tau.copy_from_slice(&other.tau);
    }

    /// Whether every number is finite.
    pub fn is_finite(&self) -> bool {
        self.t.is_finite()
            && self
                .q
                .iter()
                .chain(&self.q_dot)
                .chain(&self.tau)
                .all(|v| v.is_finite())
    }
}

/// An arm. Every method is non-blocking and allocation-free (the loop calls them each tick).
pub trait Robot: Send {
    /// Number of joints.
    fn n(&self) -> usize;

    /// Copies the newest state packet received into `state` and returns true; false (and
    /// `state` untouched) when none has arrived yet. The loop detects staleness and sequence
    /// gaps from `state.seq`.
    fn read(&mut self, state: &mut RobotState) -> bool;

    /// The state packets received so far that were newer than every one before (as of the
    /// last `read`), those superseded before the loop read them included. The loop tells
    /// packets lost (a sequence gap) from packets it slept through (its own missed deadlines)
    /// by this count: lost = seq jump − packets received in between.
    fn received(&self) -> u64;

    /// Sends the torque command u [N·m]; `seq` is the loop's tick number.
    fn send(&mut self, seq: u64, u: &[f64]);

    /// Hands the arm back to its own hold: the end of every run (a completed one after its
    /// last command, a stopped one when the bounded stop has brought it to rest).
    fn hold(&mut self);
}

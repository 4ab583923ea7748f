//! Which joints share a figure: groups from the model, at most [`MAX_PER_FIGURE`] joints each.

use frenet_robot::JointInfo;

/// Joints per figure beyond which a group is split into pages (a figure is 260 px per joint).
pub const MAX_PER_FIGURE: usize = 8;

/// Joints `range` drawn in one figure, named by `name` in the file stem (`e_q_dot_<name>`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct JointGroup {
    pub name: String,
    pub range: std::ops::Range<usize>,
}

/// Groups consecutive joints. The rule, in order:
/// 1. every joint has an actuator class (the built-in Gen3: large 1–4, small 5–7): one group
///    per run of equal classes, named by the class;
/// 2. otherwise by effort limit: a joint joins the group before it while the group's largest
///    and smallest limits stay within a factor 2 (joints without a limit group together);
///
/// then a group of more than [`MAX_PER_FIGURE`] joints is cut into pages of at most that many.
/// Groups of rule 2 and pages are named by their joints, `joints_1-8`.
pub fn joint_groups(joints: &[JointInfo]) -> Vec<JointGroup> {
    let n = joints.len();
    let mut runs: Vec<(Option<&'static str>, std::ops::Range<usize>)> = Vec::new();
    if n > 0 && joints.iter().all(|j| j.actuator.is_some()) {
        for (i, j) in joints.iter().enumerate() {
            let class = j.actuator.map(|a| a.as_str());
            match runs.last_mut() {
                Some((c, r)) if *c == class => r.end = i + 1,
                _ => runs.push((class, i..i + 1)),
            }
        }
    } else {
        let effort: Vec<Option<f64>> = joints.iter().map(|j| j.effort_limit).collect();
        by_effort(&effort)
            .into_iter()
            .for_each(|r| runs.push((None, r)));
    }
    pages(runs)
}

/// The groups of `n` joints the model of which is not known: pages of [`MAX_PER_FIGURE`].
pub fn unrated(n: usize) -> Vec<JointGroup> {
    pages(vec![(None, 0..n)])
}

/// Named groups, those of more than [`MAX_PER_FIGURE`] joints cut into pages.
fn pages(runs: Vec<(Option<&'static str>, std::ops::Range<usize>)>) -> Vec<JointGroup> {
    let mut groups = Vec::new();
    for (class, r) in runs {
        if let Some(c) = class
            && r.len() <= MAX_PER_FIGURE
        {
            groups.push(JointGroup {
                name: c.to_string(),
                range: r,
            });
            continue;
        }
        let mut a = r.start;
        while a < r.end {
            let b = (a + MAX_PER_FIGURE).min(r.end);
            groups.push(JointGroup {
                name: format!("joints_{}-{}", a + 1, b),
                range: a..b,
            });
            a = b;
        }
    }
    groups
}

/// The position limits (lower, upper) of each joint, where the model gives both.
pub fn q_limits(joints: &[JointInfo]) -> Vec<Option<(f64, f64)>> {
    joints.iter().map(|j| j.lower.zip(j.upper)).collect()
}

/// What the figures know of the joints: the groups drawn together, the position limits and
/// whether each joint rotates (its units: rad or m, N·m or N).
#[derive(Clone, Debug, Default)]
pub struct JointAxes {
    pub groups: Vec<JointGroup>,
    /// Per joint; empty when the model is not known.
    pub q_limits: Vec<Option<(f64, f64)>>,
    /// Per joint; empty when the model is not known.
    pub rotational: Vec<bool>,
}

impl JointAxes {
    /// From the model's joints.
    pub fn of_model(joints: &[JointInfo]) -> Self {
        JointAxes {
            groups: joint_groups(joints),
            q_limits: q_limits(joints),
            rotational: joints.iter().map(|j| j.kind.is_rotational()).collect(),
        }
    }

    /// `n` joints of a model not known: pages of [`MAX_PER_FIGURE`], no limits, either unit.
    pub fn unrated(n: usize) -> Self {
        JointAxes {
            groups: unrated(n),
            ..Default::default()
        }
    }

    /// Joint i's unit, `[rotational]` or `[translational]` from its kind, both when unknown.
    pub fn unit(&self, i: usize, rotational: &str, translational: &str) -> String {
        match self.rotational.get(i) {
            Some(true) => format!("[{rotational}]"),
            Some(false) => format!("[{translational}]"),
            None => format!("[{rotational} or {translational}]"),
        }
    }
}

/// Runs of consecutive joints whose effort limits stay within a factor 2 of each other.
fn by_effort(effort: &[Option<f64>]) -> Vec<std::ops::Range<usize>> {
    // Each run with the (smallest, largest) limit in it, None for joints without one.
    type Span = Option<(f64, f64)>;
    let mut out: Vec<(std::ops::Range<usize>, Span)> = Vec::new();
    for (i, e) in effort.iter().enumerate() {
        let e = e.filter(|v| v.is_finite() && *v > 0.0);
        if let Some((r, span)) = out.last_mut() {
            let joined = match (*span, e) {
                (None, None) => Some(None),
                (Some((lo, hi)), Some(v)) if v.max(hi) <= 2.0 * v.min(lo) => {
                    Some(Some((v.min(lo), v.max(hi))))
                }
                _ => None,
            };
            if let Some(s) = joined {
                r.end = i + 1;
                *span = s;
                continue;
            }
        }
        out.push((i..i + 1, e.map(|v| (v, v))));
    }
    out.into_iter().map(|(r, _)| r).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(g: &[JointGroup]) -> Vec<(String, std::ops::Range<usize>)> {
        g.iter()
            .map(|g| (g.name.clone(), g.range.clone()))
            .collect()
    }

    #[test]
    fn the_gen3_keeps_large_and_small() {
        let m = frenet_robot::Model::builtin("kinova-gen3").unwrap();
        assert_eq!(
            names(&joint_groups(m.joints())),
            [("large".into(), 0..4), ("small".into(), 4..7)]
        );
    }

    #[test]
    fn units_follow_the_joint_kinds() {
        let gen3 = frenet_robot::Model::builtin("kinova-gen3").unwrap();
        let a = JointAxes::of_model(gen3.joints());
        assert_eq!(a.unit(6, "rad", "m"), "[rad]");
        let mut prismatic = gen3.joints()[..2].to_vec();
        prismatic[1].kind = frenet_robot::JointKind::Prismatic;
        let a = JointAxes::of_model(&prismatic);
        assert_eq!(
            (a.unit(0, "N·m", "N"), a.unit(1, "N·m", "N")),
            ("[N·m]".into(), "[N]".into())
        );
        assert_eq!(JointAxes::unrated(3).unit(2, "rad", "m"), "[rad or m]");
    }

    #[test]
    fn efforts_within_a_factor_two_share_a_group() {
        let r = by_effort(&[
            Some(39.0),
            Some(39.0),
            Some(25.0),
            Some(9.0),
            Some(9.0),
            None,
            None,
            Some(100.0),
            Some(40.0),
        ]);
        // 39, 39, 25 (39/25 < 2); 9, 9; the two without; 100; 40 (100/40 > 2).
        assert_eq!(r, [0..3, 3..5, 5..7, 7..8, 8..9]);
    }

    #[test]
    fn thirty_equal_joints_make_pages_of_at_most_eight() {
        let m = frenet_robot::testing::random_chain(30, 7);
        let g = joint_groups(m.joints());
        assert_eq!(
            names(&g),
            [
                ("joints_1-8".into(), 0..8),
                ("joints_9-16".into(), 8..16),
                ("joints_17-24".into(), 16..24),
                ("joints_25-30".into(), 24..30)
            ]
        );
    }
}

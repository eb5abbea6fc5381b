//! The groups of stacks that met slower than the resting speed at one instant: each slides on
//! as one body with every stack that met it so (`collide_stacks`).

use crate::event::instant::InstantList;
use crate::math::Real;
use serde::{Deserialize, Serialize};

/// The feet of the stacks that met slowly now, each with its group (named after one of its
/// feet); the entries of another instant are forgotten.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub(super) struct SlidingGroups(InstantList<(u32, u32)>);

impl SlidingGroups {
    /// Joins the groups of feet `a` and `b` at `now` (a foot not met before at `now` is a group
    /// of its own) and returns the feet of the joined group, in the order they first met.
    pub(super) fn join(&mut self, now: Real, a: u32, b: u32) -> Vec<u32> {
        let members = self.0.at(now);
        let mut group = |foot: u32| match members.iter().find(|m| m.0 == foot) {
            Some(m) => m.1,
            None => {
                // A group is named after one of its feet, so a new foot names no group yet.
                members.push((foot, foot));
                foot
            }
        };
        let (ga, gb) = (group(a), group(b));
        for m in members.iter_mut() {
            if m.1 == gb {
                m.1 = ga;
            }
        }
        members.iter().filter(|m| m.1 == ga).map(|m| m.0).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stacks_meeting_at_one_instant_join_into_one_group_and_a_new_instant_starts_afresh() {
        let mut groups = SlidingGroups::default();
        assert_eq!(groups.join(0.5, 1, 2), vec![1, 2]);
        assert_eq!(groups.join(0.5, 3, 4), vec![3, 4], "a separate meeting");
        assert_eq!(groups.join(0.5, 4, 2), vec![1, 2, 3, 4], "two groups join");
        assert_eq!(groups.join(0.5, 1, 3), vec![1, 2, 3, 4], "already one group");
        assert_eq!(groups.join(0.75, 5, 1), vec![5, 1], "the earlier instant is forgotten");
    }
}

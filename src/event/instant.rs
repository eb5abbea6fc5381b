//! Scratch lists that hold for one instant of simulated time only.

use crate::math::Real;

/// A list whose entries belong to one instant: asked for at another instant it is empty.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct InstantList<T> {
    time: Real,
    items: Vec<T>,
}

impl<T> Default for InstantList<T> {
    fn default() -> Self {
        InstantList { time: Real::NAN, items: Vec::new() }
    }
}

impl<T> InstantList<T> {
    /// The entries of instant `now`, to add to (the old instant's are dropped first).
    pub fn at(&mut self, now: Real) -> &mut Vec<T> {
        if self.time != now {
            self.items.clear();
            self.time = now;
        }
        &mut self.items
    }

    /// The entries of instant `now` (none if the list holds another instant).
    pub fn get(&self, now: Real) -> &[T] {
        if self.time == now { &self.items } else { &[] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_last_one_instant() {
        let mut list = InstantList::default();
        assert!(list.get(0.0).is_empty());
        list.at(1.5).push(7);
        list.at(1.5).push(8);
        assert_eq!(list.get(1.5), &[7, 8]);
        assert!(list.get(2.0).is_empty());
        list.at(2.0).push(9);
        assert_eq!(list.get(2.0), &[9]);
        assert!(list.get(1.5).is_empty());
    }
}

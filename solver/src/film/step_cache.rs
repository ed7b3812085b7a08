//! The last two steps of a film with a history (`jfo`), by their key (the
//! step's length and the state it steps to), with the contents each would
//! commit.
//!
//! The integrator asks for the same step more than once: its error check
//! and its commit ask for the accepted stage again, and a finite-difference
//! Jacobian perturbs the state one column at a time, some columns (the
//! cylinder's gas mass) without changing what the film sees. With the two
//! latest steps kept, a column that returns to the base state costs no QP.
//! A step asked again moves to the front; [`StepCache::front`] is the step
//! that [`crate::film::cavitation::CavitatingFilm::commit`] accepts.

use crate::film::jfo::JfoHistory;

/// One step: its key, solution, and the contents and cavitated nodes it
/// would commit.
#[derive(Debug, Clone)]
struct Entry<K, S> {
    key: K,
    solution: S,
    mass: Vec<f64>,
    cavitated: Vec<bool>,
}

/// The two latest steps, the latest first.
#[derive(Debug, Clone)]
pub(crate) struct StepCache<K, S> {
    entries: [Option<Entry<K, S>>; 2],
}

impl<K: PartialEq, S> Default for StepCache<K, S> {
    fn default() -> Self {
        Self {
            entries: [None, None],
        }
    }
}

impl<K: PartialEq, S> StepCache<K, S> {
    /// Forgets both steps (after a commit or a reset their history is gone).
    pub fn clear(&mut self) {
        self.entries = [None, None];
    }

    /// Whether a step of `key` is kept; if so it becomes the front one.
    pub fn touch(&mut self, key: &K) -> bool {
        match &self.entries {
            [Some(e), _] if e.key == *key => true,
            [_, Some(e)] if e.key == *key => {
                self.entries.swap(0, 1);
                true
            }
            _ => false,
        }
    }

    /// The front step's solution (after [`Self::touch`] or [`Self::insert`]).
    pub fn front_solution(&self) -> Option<&S> {
        self.entries[0].as_ref().map(|e| &e.solution)
    }

    /// The front step: key, contents and cavitated nodes.
    pub fn front(&self) -> Option<(&K, &[f64], &[bool])> {
        self.entries[0]
            .as_ref()
            .map(|e| (&e.key, e.mass.as_slice(), e.cavitated.as_slice()))
    }

    /// Keeps a new step in front, dropping the older of the two (whose
    /// buffers it reuses); returns its solution.
    pub fn insert(&mut self, key: K, solution: S, mass: &[f64], cavitated: &[bool]) -> &S {
        let (mut m, mut c) = match self.entries[1].take() {
            Some(e) => (e.mass, e.cavitated),
            None => (Vec::new(), Vec::new()),
        };
        m.clear();
        m.extend_from_slice(mass);
        c.clear();
        c.extend_from_slice(cavitated);
        self.entries.swap(0, 1);
        &self.entries[0]
            .insert(Entry {
                key,
                solution,
                mass: m,
                cavitated: c,
            })
            .solution
    }
}

impl<P: PartialEq, S> StepCache<(f64, P), S> {
    /// Commits the front step (key `(dt, state)`) to `history` and forgets
    /// both: the history they stepped from is gone.
    pub fn commit_front(&mut self, history: &mut JfoHistory) {
        if let Some(((dt, _), mass, cavitated)) = self.front() {
            history.commit(mass, *dt, cavitated);
        }
        self.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_the_two_latest_steps_and_moves_a_repeated_one_to_the_front() {
        let mut c: StepCache<u32, &str> = StepCache::default();
        assert!(!c.touch(&1));
        c.insert(1, "a", &[1.0], &[false]);
        c.insert(2, "b", &[2.0], &[true]);
        assert_eq!(c.front_solution(), Some(&"b"));
        assert!(c.touch(&1));
        let (key, mass, cav) = c.front().unwrap();
        assert_eq!((*key, mass, cav), (1, &[1.0][..], &[false][..]));
        // The third drops the older of the two (2, after 1 was touched).
        c.insert(3, "c", &[3.0], &[false]);
        assert!(!c.touch(&2));
        assert!(c.touch(&1));
        c.clear();
        assert!(!c.touch(&1) && c.front().is_none());
    }
}

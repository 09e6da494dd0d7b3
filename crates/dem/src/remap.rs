//! Where a particle's row was before a re-sort or a removal: the contact histories
//! (pair springs, wall springs) are carried across list rebuilds by particle id.

/// The old storage row of each particle, looked up by id (or the identity when the
/// storage order did not change).
pub(crate) struct OldRows {
    /// `(id, old row)` sorted by id; `None` when the order is unchanged.
    index: Option<Vec<(u64, u32)>>,
}

impl OldRows {
    /// The map from the ids in old storage order to those in the new order.
    pub(crate) fn new(old_ids: &[u64], ids: &[u64]) -> OldRows {
        if old_ids == ids {
            return OldRows { index: None };
        }
        let mut index: Vec<(u64, u32)> = old_ids
            .iter()
            .enumerate()
            .map(|(k, &id)| (id, k as u32))
            .collect();
        index.sort_unstable();
        OldRows { index: Some(index) }
    }

    /// The old row of the particle now at row `row` with id `id`, if it existed.
    #[inline]
    pub(crate) fn of(&self, row: usize, id: u64) -> Option<usize> {
        match &self.index {
            None => Some(row),
            Some(index) => index
                .binary_search_by_key(&id, |e| e.0)
                .ok()
                .map(|k| index[k].1 as usize),
        }
    }
}

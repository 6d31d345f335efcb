//! Many short lists of ids in one buffer, one list per key, for tables that
//! are built once and then only read: one allocation instead of one per key.

/// The lists of keys `0..len()`, each in the order its ids were given.
#[derive(Clone, Debug, Default)]
pub(crate) struct Lists {
    /// Where each key's list starts in `ids`; one more entry than keys.
    start: Vec<u32>,
    ids: Vec<u32>,
}

impl Lists {
    /// The lists of `keys` keys holding each `(key, id)` pair, in the order given.
    pub(crate) fn build(keys: usize, pairs: impl Iterator<Item = (u32, u32)> + Clone) -> Lists {
        let mut start = vec![0u32; keys + 1];
        for (key, _) in pairs.clone() {
            start[key as usize + 1] += 1;
        }
        for k in 0..keys {
            start[k + 1] += start[k];
        }
        let mut next = start.clone();
        let mut ids = vec![0u32; start[keys] as usize];
        for (key, id) in pairs {
            ids[next[key as usize] as usize] = id;
            next[key as usize] += 1;
        }
        Lists { start, ids }
    }

    /// How many keys there are.
    pub(crate) fn len(&self) -> usize {
        self.start.len().saturating_sub(1)
    }

    /// The list of `key`.
    pub(crate) fn get(&self, key: u32) -> &[u32] {
        let k = key as usize;
        &self.ids[self.start[k] as usize..self.start[k + 1] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::Lists;

    #[test]
    fn each_key_lists_its_ids_in_the_order_given() {
        let lists = Lists::build(4, [(2, 7), (0, 1), (2, 3), (0, 9)].into_iter());
        assert_eq!(lists.len(), 4);
        assert_eq!(lists.get(0), &[1, 9]);
        assert!(lists.get(1).is_empty());
        assert_eq!(lists.get(2), &[7, 3]);
        assert!(lists.get(3).is_empty());
    }
}

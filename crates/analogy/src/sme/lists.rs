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

/// Lists of ids in one buffer, one per key, each of which can be replaced:
/// the new list goes at the end and the old one is left unused. A key never
/// given a list has an empty one.
#[derive(Clone, Debug, Default)]
pub(crate) struct Arena {
    /// Each key's list as (start, end) in `ids`.
    range: Vec<(u32, u32)>,
    ids: Vec<u32>,
}

impl Arena {
    /// `keys` empty lists.
    pub(crate) fn new(keys: usize) -> Arena {
        Arena {
            range: vec![(0, 0); keys],
            ids: Vec::new(),
        }
    }

    /// The list of `key`.
    pub(crate) fn get(&self, key: u32) -> &[u32] {
        let (start, end) = self.range.get(key as usize).copied().unwrap_or_default();
        &self.ids[start as usize..end as usize]
    }

    /// Makes `list` the list of `key`.
    pub(crate) fn set(&mut self, key: u32, list: &[u32]) {
        if self.range.len() <= key as usize {
            self.range.resize(key as usize + 1, (0, 0));
        }
        let start = self.ids.len() as u32;
        self.ids.extend_from_slice(list);
        self.range[key as usize] = (start, self.ids.len() as u32);
    }
}

#[cfg(test)]
mod tests {
    use super::{Arena, Lists};

    #[test]
    fn each_key_lists_its_ids_in_the_order_given() {
        let lists = Lists::build(4, [(2, 7), (0, 1), (2, 3), (0, 9)].into_iter());
        assert_eq!(lists.len(), 4);
        assert_eq!(lists.get(0), &[1, 9]);
        assert!(lists.get(1).is_empty());
        assert_eq!(lists.get(2), &[7, 3]);
        assert!(lists.get(3).is_empty());
    }

    #[test]
    fn a_replaced_list_is_the_new_one() {
        let mut arena = Arena::new(3);
        arena.set(1, &[4, 5]);
        arena.set(0, &[6]);
        arena.set(1, &[7]);
        assert_eq!(arena.get(0), &[6]);
        assert_eq!(arena.get(1), &[7]);
        assert!(arena.get(2).is_empty());
        arena.set(5, &[8]);
        assert_eq!(arena.get(5), &[8]);
        assert!(arena.get(4).is_empty() && arena.get(9).is_empty());
    }
}

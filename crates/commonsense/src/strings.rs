//! The string tables an index is built with (concept keys, pooled edge
//! strings): each distinct string stored once, in shards chosen by hash so
//! that parser threads can intern into one table at the same time.

use std::sync::{Mutex, MutexGuard, PoisonError};

use crate::error::CommonsenseError;

/// log2 of the shards per table: enough that a few parser threads rarely
/// wait for each other.
const SHARD_BITS: u32 = 6;
/// Shards per table.
pub(crate) const SHARDS: usize = 1 << SHARD_BITS;
/// Strings one shard may hold, so that every shard-tagged id fits in a u32
/// and none of them is `u32::MAX` (the format's "absent").
const SHARD_CAPACITY: u32 = (1 << (32 - SHARD_BITS)) - 1;

/// The hash strings are interned by, the same on every thread so importers
/// can hash off the thread that builds the index. FxHash is fast but leaves
/// its low bits weak; the final mix lets both the shard and the bucket bits vary.
pub(crate) fn text_hash(text: &[u8]) -> u64 {
    let mut hasher = rustc_hash::FxHasher::default();
    std::hash::Hasher::write(&mut hasher, text);
    let x = std::hash::Hasher::finish(&hasher);
    let x = (x ^ (x >> 32)).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    x ^ (x >> 29)
}

/// The shard a string of this hash goes to (bits that neither the slot
/// tag nor the first slot tried uses).
fn shard_of(hash: u64) -> usize {
    (hash >> 32) as usize & (SHARDS - 1)
}

/// The shard of an id and the string's number within it.
pub(crate) fn split_id(id: u32) -> (usize, u32) {
    (id as usize & (SHARDS - 1), id >> SHARD_BITS)
}

/// Bytes of a string a table slot keeps itself, so that a look-up of a
/// short string touches one cache line and not the string's bytes too.
const INLINE: usize = 16;
/// The length of one encoded slot: tag, number + 1 (0 for an empty slot),
/// start and length of the bytes (u32 each), then the first INLINE bytes
/// zero-padded (with the length, equal heads mean equal short strings).
const SLOT_LEN: usize = 16 + INLINE;
/// Tables at least this large ask for huge pages: their look-ups land at
/// random, and a TLB miss per look-up costs as much as the cache miss.
const HUGE_TABLE: usize = 2 << 20;

/// Zeroed memory for a slot table: large ones in an anonymous mapping that
/// asks for huge pages, small ones on the heap.
enum TableMemory {
    Heap(Vec<u8>),
    Mapped(memmap2::MmapMut),
}

impl TableMemory {
    fn zeroed(len: usize) -> std::io::Result<TableMemory> {
        if len < HUGE_TABLE {
            return Ok(TableMemory::Heap(vec![0; len]));
        }
        let map = memmap2::MmapMut::map_anon(len)?;
        #[cfg(target_os = "linux")]
        {
            // Only a hint: without huge pages the table still works.
            let _ = map.advise(memmap2::Advice::HugePage);
        }
        Ok(TableMemory::Mapped(map))
    }

    fn bytes(&self) -> &[u8] {
        match self {
            TableMemory::Heap(bytes) => bytes,
            TableMemory::Mapped(map) => map,
        }
    }

    fn bytes_mut(&mut self) -> &mut [u8] {
        match self {
            TableMemory::Heap(bytes) => bytes,
            TableMemory::Mapped(map) => map,
        }
    }
}

impl Default for TableMemory {
    fn default() -> Self {
        TableMemory::Heap(Vec::new())
    }
}

/// Why a shard could not take a string.
enum Refused {
    Full,
    Memory(std::io::Error),
}

fn u32_at(slot: &[u8], at: usize) -> u32 {
    slot.get(at..at + 4)
        .and_then(|b| b.try_into().ok())
        .map_or(0, u32::from_le_bytes)
}

/// One shard: its strings back to back, and an open-addressing table
/// (linear probing, at most half full, two slots to a cache line) from hash
/// to string.
#[derive(Default)]
pub(crate) struct Shard {
    table: TableMemory,
    bytes: Vec<u8>,
    spans: Vec<(u32, u32)>,
}

impl Shard {
    /// The number of strings.
    pub(crate) fn len(&self) -> usize {
        self.spans.len()
    }

    /// The bytes of string number `local` (empty for a number not given out).
    pub(crate) fn get(&self, local: u32) -> &[u8] {
        span_bytes(&self.bytes, &self.spans, local)
    }

    fn slots(&self) -> usize {
        self.table.bytes().len() / SLOT_LEN
    }

    /// The number of `text`, stored now if new.
    fn intern(&mut self, text: &[u8], hash: u64) -> Result<u32, Refused> {
        if self.spans.len() * 2 >= self.slots() {
            self.grow().map_err(Refused::Memory)?;
        }
        let tag = hash as u32;
        let mut head = [0u8; INLINE];
        let head_len = text.len().min(INLINE);
        head[..head_len].copy_from_slice(&text[..head_len]);
        let mask = self.slots() - 1;
        let mut at = tag as usize & mask;
        loop {
            let slot = self
                .table
                .bytes()
                .get(at * SLOT_LEN..(at + 1) * SLOT_LEN)
                .unwrap_or(&[]);
            let number = u32_at(slot, 4);
            if number == 0 {
                break;
            }
            if u32_at(slot, 0) == tag
                && u32_at(slot, 12) as usize == text.len()
                && slot.get(16..) == Some(&head[..])
                && (text.len() <= INLINE || {
                    let start = u32_at(slot, 8) as usize;
                    self.bytes.get(start..start + text.len()) == Some(text)
                })
            {
                return Ok(number - 1);
            }
            at = (at + 1) & mask;
        }
        let local = u32::try_from(self.spans.len())
            .ok()
            .filter(|&n| n < SHARD_CAPACITY)
            .ok_or(Refused::Full)?;
        let start = u32::try_from(self.bytes.len()).map_err(|_| Refused::Full)?;
        let end = u32::try_from(self.bytes.len() + text.len()).map_err(|_| Refused::Full)?;
        self.bytes.extend_from_slice(text);
        self.spans.push((start, end));
        if let Some(slot) = self
            .table
            .bytes_mut()
            .get_mut(at * SLOT_LEN..(at + 1) * SLOT_LEN)
        {
            slot[0..4].copy_from_slice(&tag.to_le_bytes());
            slot[4..8].copy_from_slice(&(local + 1).to_le_bytes());
            slot[8..12].copy_from_slice(&start.to_le_bytes());
            slot[12..16].copy_from_slice(&(end - start).to_le_bytes());
            slot[16..].copy_from_slice(&head);
        }
        Ok(local)
    }

    /// Reads the first slot each of these (hash, length) would try, then
    /// the bytes of long strings whose tag it holds, so the cache lines are
    /// on their way before the look-ups need them.
    fn touch(&self, strings: impl Iterator<Item = (u64, usize)> + Clone) -> u32 {
        let table = self.table.bytes();
        let mask = self.slots().wrapping_sub(1);
        let slot_of = |hash: u64| {
            let at = (hash as u32 as usize & mask) * SLOT_LEN;
            table.get(at..at + SLOT_LEN).unwrap_or(&[])
        };
        let slots = strings
            .clone()
            .map(|(hash, _)| slot_of(hash).first().copied().unwrap_or(0) as u32)
            .fold(0, u32::wrapping_add);
        let long = strings
            .filter(|&(_, len)| len > INLINE)
            .map(|(hash, _)| {
                let slot = slot_of(hash);
                if u32_at(slot, 0) != hash as u32 {
                    return 0;
                }
                let start = u32_at(slot, 8) as usize;
                self.bytes.get(start).copied().unwrap_or(0) as u32
            })
            .fold(0, u32::wrapping_add);
        slots.wrapping_add(long)
    }

    /// Doubles the table, placing every string again by its tag.
    fn grow(&mut self) -> std::io::Result<()> {
        let size = (self.slots() * 2).max(16);
        let mut table = TableMemory::zeroed(size * SLOT_LEN)?;
        let mask = size - 1;
        let new = table.bytes_mut();
        for slot in self.table.bytes().chunks_exact(SLOT_LEN) {
            if u32_at(slot, 4) == 0 {
                continue;
            }
            let mut at = u32_at(slot, 0) as usize & mask;
            while u32_at(&new[at * SLOT_LEN..], 4) != 0 {
                at = (at + 1) & mask;
            }
            new[at * SLOT_LEN..(at + 1) * SLOT_LEN].copy_from_slice(slot);
        }
        self.table = table;
        Ok(())
    }
}

fn span_bytes<'b>(bytes: &'b [u8], spans: &[(u32, u32)], local: u32) -> &'b [u8] {
    spans
        .get(local as usize)
        .and_then(|&(start, end)| bytes.get(start as usize..end as usize))
        .unwrap_or(&[])
}

/// A table of distinct strings split over shards by hash. A string's id is
/// its number in its shard shifted left by SHARD_BITS, or'ed with the shard.
pub(crate) struct ShardedStrings {
    shards: Vec<Mutex<Shard>>,
    what: &'static str,
}

impl ShardedStrings {
    /// An empty table; `what` names its strings in limit errors.
    pub(crate) fn new(what: &'static str) -> ShardedStrings {
        ShardedStrings {
            shards: (0..SHARDS).map(|_| Mutex::default()).collect(),
            what,
        }
    }

    /// The id of `text` (whose `text_hash` is `hash`), stored now if new.
    pub(crate) fn intern(&self, text: &str, hash: u64) -> Result<u32, CommonsenseError> {
        let shard = shard_of(hash);
        let local = self
            .lock(shard)
            .intern(text.as_bytes(), hash)
            .map_err(|refused| self.refusal(refused))?;
        Ok(join_id(shard, local))
    }

    /// Interns a batch of strings (`(hash, start, end)`, the bytes given by
    /// `text_of(start, end)`), setting `ids[i]` for request `i`. Requests are grouped by shard, so
    /// each shard is locked once, and each shard's slots are read before the
    /// look-ups, so that their cache misses overlap instead of queueing.
    pub(crate) fn intern_batch<'t>(
        &self,
        text_of: impl Fn(u32, u32) -> &'t [u8],
        requests: &[(u64, u32, u32)],
        ids: &mut Vec<u32>,
    ) -> Result<(), CommonsenseError> {
        let mut starts = [0u32; SHARDS + 1];
        for &(hash, _, _) in requests {
            starts[shard_of(hash) + 1] += 1;
        }
        for i in 1..=SHARDS {
            starts[i] += starts[i - 1];
        }
        let mut next = starts;
        let mut order = vec![0u32; requests.len()];
        for (i, &(hash, _, _)) in requests.iter().enumerate() {
            let slot = &mut next[shard_of(hash)];
            order[*slot as usize] = i as u32;
            *slot += 1;
        }
        ids.clear();
        ids.resize(requests.len(), 0);
        for shard in 0..SHARDS {
            let group = &order[starts[shard] as usize..starts[shard + 1] as usize];
            if group.is_empty() {
                continue;
            }
            let mut guard = self.lock(shard);
            std::hint::black_box(guard.touch(group.iter().map(|&i| {
                let (hash, start, end) = requests[i as usize];
                (hash, text_of(start, end).len())
            })));
            for &i in group {
                let (hash, start, end) = requests[i as usize];
                let local = guard
                    .intern(text_of(start, end), hash)
                    .map_err(|r| self.refusal(r))?;
                ids[i as usize] = join_id(shard, local);
            }
        }
        Ok(())
    }

    fn lock(&self, shard: usize) -> MutexGuard<'_, Shard> {
        self.shards[shard]
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
    }

    fn refusal(&self, refused: Refused) -> CommonsenseError {
        CommonsenseError::TooLarge(match refused {
            Refused::Full => format!(
                "more than {SHARD_CAPACITY} {} (or 4 GiB of them) in one of {SHARDS} shards",
                self.what
            ),
            Refused::Memory(e) => format!("no memory for the table of {}: {e}", self.what),
        })
    }

    /// Every shard, locked, in shard order, for writing the index.
    pub(crate) fn lock_all(&self) -> Vec<MutexGuard<'_, Shard>> {
        self.shards
            .iter()
            .map(|shard| shard.lock().unwrap_or_else(PoisonError::into_inner))
            .collect()
    }
}

/// The id of string number `local` of `shard`.
pub(crate) fn join_id(shard: usize, local: u32) -> u32 {
    local << SHARD_BITS | shard as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_strings_share_an_id_and_different_ones_do_not() {
        let table = ShardedStrings::new("strings");
        let words = ["pill", "medicine", "vitamin", "pill", "", "medicine"];
        let ids: Vec<u32> = words
            .iter()
            .map(|w| table.intern(w, text_hash(w.as_bytes())).unwrap())
            .collect();
        assert_eq!(ids[0], ids[3]);
        assert_eq!(ids[1], ids[5]);
        assert_ne!(ids[0], ids[1]);
        assert_ne!(ids[0], ids[4]);
        let shards = table.lock_all();
        for (word, id) in words.iter().zip(&ids) {
            let (shard, local) = split_id(*id);
            assert_eq!(shards[shard].get(local), word.as_bytes());
            assert_eq!(join_id(shard, local), *id);
        }
        assert_eq!(shards.iter().map(|s| s.len()).sum::<usize>(), 4);
    }

    #[test]
    fn a_forced_hash_collision_still_keeps_strings_apart() {
        let table = ShardedStrings::new("strings");
        let a = table.intern("weekday", 42).unwrap();
        let b = table.intern("weekend", 42).unwrap();
        assert_ne!(a, b);
        assert_eq!(table.intern("weekday", 42).unwrap(), a);
    }
}

//! Properties every match must have, over many random case pairs.

use std::collections::HashSet;

use candor_analogy::{match_cases, synthetic_pair, SmeParams};

#[test]
fn mappings_are_one_to_one_and_best_first() {
    let params = SmeParams::default();
    for seed in 0..40 {
        let pair = synthetic_pair(30 + seed as usize, 0.3, seed).unwrap();
        let m = match_cases(&pair.base, &pair.target, &params);
        // SME v4 applies the greedy cutoff to merge-time scores and rescores
        // afterwards, so a later mapping may score far below the best; the
        // order still holds.
        for pair in m.mappings.windows(2) {
            assert!(
                pair[0].score >= pair[1].score,
                "seed {seed}: not best first"
            );
        }
        for mapping in &m.mappings {
            let bases: HashSet<_> = mapping.entity_pairs.iter().map(|p| &p.0).collect();
            let targets: HashSet<_> = mapping.entity_pairs.iter().map(|p| &p.1).collect();
            assert_eq!(
                bases.len(),
                mapping.entity_pairs.len(),
                "seed {seed}: a base entity maps twice"
            );
            assert_eq!(
                targets.len(),
                mapping.entity_pairs.len(),
                "seed {seed}: a target entity maps twice"
            );
            assert!(mapping.normalized > 0.0 && mapping.normalized <= 1.0);
        }
        assert!(m.mappings.len() <= params.max_mappings);
    }
}

#[test]
fn a_case_matched_with_itself_is_the_identity_with_similarity_one() {
    let params = SmeParams::default();
    for seed in 0..20 {
        let pair = synthetic_pair(40, 0.0, seed).unwrap();
        let m = match_cases(&pair.base, &pair.base, &params);
        let best = m.best().unwrap();
        assert!(
            (best.normalized - 1.0).abs() < 1e-9,
            "seed {seed}: {}",
            best.normalized
        );
        assert!(best.entity_pairs.iter().all(|(b, t)| b == t));
        assert!(best.candidate_inferences.is_empty());
    }
}

#[test]
fn a_renamed_copy_recovers_every_entity() {
    let params = SmeParams::default();
    for seed in 0..20 {
        let pair = synthetic_pair(60, 0.0, seed).unwrap();
        let m = match_cases(&pair.base, &pair.target, &params);
        let best = m.best().unwrap();
        for expected in &pair.renaming {
            assert!(
                best.entity_pairs.contains(expected),
                "seed {seed}: {expected:?}"
            );
        }
    }
}

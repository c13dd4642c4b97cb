//! Invariants of the solver on random chains.

mod common;

use cable_graph::{Method, SolverConfig};
use common::{Chain, chain, max_diff, vec2};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 1 } else { 128 }))]

    /// Moving every target and the initial estimate by t moves the solution by t (relative
    /// factors are translation invariant). Holds for robust kernels too, started from x0 + t.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn translating_targets_translates_solution(chain in chain(12, true), t in vec2(1000.0)) {
        let (x, _) = chain.solve(SolverConfig::default());
        let mut moved = chain.clone();
        for p in &mut moved.nodes {
            *p += t;
        }
        for u in &mut moved.unary {
            u.target += t;
        }
        let (y, _) = moved.solve(SolverConfig::default());
        let shifted: Vec<_> = x.iter().map(|p| p + t).collect();
        prop_assert!(max_diff(&y, &shifted) < 1e-7, "diff {}", max_diff(&y, &shifted));
    }

    /// Levenberg-Marquardt never increases the cost: after k iterations the cost is at most
    /// that after k − 1 (up to the rounding of the cost's own summation).
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn cost_never_increases(chain in chain(12, true)) {
        let mut previous = f64::INFINITY;
        for k in 1..=12 {
            let (_, report) = chain.solve(SolverConfig {
                method: Method::LevenbergMarquardt,
                max_iterations: k,
                ..SolverConfig::default()
            });
            prop_assert!(report.final_cost <= report.initial_cost * (1.0 + 1e-12));
            prop_assert!(report.final_cost <= previous * (1.0 + 1e-12) + 1e-300,
                "k={k}: {} after {}", report.final_cost, previous);
            previous = report.final_cost;
            if report.termination.is_converged() {
                break;
            }
        }
    }

    /// The order of the unary factors does not matter: sorted (the fused fast path),
    /// reversed within each node, and shuffled (the scattered path) agree, and so do their
    /// marginals.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn unary_order_is_irrelevant(chain in chain(12, true), seed in any::<u64>()) {
        let (x, rx) = chain.solve(SolverConfig::default());
        let mut reordered: Chain = chain.clone();
        reordered.unary.reverse();
        reordered.unary.sort_by_key(|u| u.node); // stable: reversed within each node
        let (y, _) = reordered.solve(SolverConfig::default());
        prop_assert!(max_diff(&x, &y) < 1e-7);
        let mut shuffled: Chain = chain.clone();
        // A deterministic Fisher-Yates shuffle from the seed.
        let mut state = seed | 1;
        for i in (1..shuffled.unary.len()).rev() {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            shuffled.unary.swap(i, (state % (i as u64 + 1)) as usize);
        }
        let (z, rz) = shuffled.solve(SolverConfig::default());
        prop_assert!(max_diff(&x, &z) < 1e-7, "diff {}", max_diff(&x, &z));
        prop_assert_eq!(rx.iterations, rz.iterations);
        prop_assert!((rx.final_cost - rz.final_cost).abs() <= 1e-9 * rx.final_cost.max(1.0));
        let m1 = common::marginals(&chain, &x);
        let m2 = common::marginals(&shuffled, &x);
        for (a, b) in m1.iter().zip(&m2) {
            prop_assert!((a - b).abs().max() <= 1e-9 * b.abs().max());
        }
    }

    /// Reversing the chain (node i ↔ n−1−i, deltas negated) reverses the solution.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn reversing_the_chain_reverses_the_solution(chain in chain(12, true)) {
        let n = chain.nodes.len();
        let (x, _) = chain.solve(SolverConfig::default());
        let mut rev = chain.clone();
        rev.nodes.reverse();
        rev.between.reverse();
        for b in &mut rev.between {
            b.delta = -b.delta;
        }
        for u in &mut rev.unary {
            u.node = n - 1 - u.node;
        }
        // Reversed node order makes the unary slice descending: the scattered path.
        let (mut y, _) = rev.solve(SolverConfig::default());
        y.reverse();
        prop_assert!(max_diff(&x, &y) < 1e-7);
    }
}

//! Which object of one side stands for which object of the other: the best assignment
//! between the objects of two scenes under a pair score, found exactly.
//!
//! Both the hand-coded distance and the network's input decide correspondence this way,
//! each with its own score: every object is used at most once, objects may be left without a
//! partner (the sides may differ in number), and assignments compare by a *rank* first
//! (how well they match) and a *cost* second. The search is dynamic programming over the
//! first side's objects in turn and the set of the second side's objects taken so far, so it
//! is exact and costs `m · 2ⁿ · n` steps: nothing for the report's three objects, a few
//! thousand for the service's limit of eight.

use crate::world::Scene;
use crate::world::scene::next_permutation;

/// An assignment's quality: lower rank is better; among equal ranks, lower cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Value {
    /// How well the assignment matches, summed over its pairs and left-over objects.
    pub rank: u32,
    /// What it costs, summed likewise.
    pub cost: f64,
}

impl Value {
    const ZERO: Value = Value { rank: 0, cost: 0.0 };

    fn plus(self, rank: u32, cost: f64) -> Self {
        Self { rank: self.rank + rank, cost: self.cost + cost }
    }

    fn better_than(self, other: Option<Value>) -> bool {
        other.is_none_or(|o| self.rank < o.rank || (self.rank == o.rank && self.cost < o.cost))
    }
}

/// What pairing two objects scores.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PairScore {
    pub rank: u32,
    pub cost: f64,
    /// Whether the pair is *marked* (see [`best_assignment`]'s `require_mark`).
    pub marked: bool,
}

/// The most objects the second side may have: the search is over its subsets.
pub(crate) const MAX_OBJECTS: usize = 16;

/// The most assignments tied in rank that are looked at (past it, the first in the
/// search's order: a world of more look-alikes than any shipped one has).
pub(crate) const MAX_TIED: usize = 64;

/// One level of feature match in a pair's rank, for scores that rank features first and
/// break ties by a small bit (whether two objects started alike): more than all the pairs'
/// bits together, so that summed over an assignment the levels decide first.
pub(crate) const MATCH_LEVEL: u32 = 2 * (MAX_OBJECTS as u32 + 1);

/// How a link of one side fares under an assignment of the two sides' objects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum LinkMatch {
    /// Seen on both sides between partners.
    Kept,
    /// An observed link that the partners of its objects do not stand in (or an object of it
    /// has no partner).
    Missing,
    /// An internal link that the partners of its objects do not stand in.
    Extra,
}

/// Every link of the two scenes under the assignment `partner` (each observed object's
/// internal partner, if any): observed links first, then the internal links no observed
/// link keeps, each with its predicate and whether it held in its side's first state (a
/// kept link: on both sides).
pub(crate) fn link_matches<'s>(
    observed: &'s Scene,
    internal: &'s Scene,
    partner: &[Option<usize>],
) -> Vec<(&'s str, LinkMatch, bool)> {
    let mut kept = vec![false; internal.links().len()];
    let mut matches = Vec::with_capacity(observed.links().len() + internal.links().len());
    for link in observed.links() {
        let found = match (partner.get(link.from).copied().flatten(), partner.get(link.to).copied().flatten()) {
            (Some(from), Some(to)) => {
                internal.links().iter().position(|l| l.predicate == link.predicate && l.from == from && l.to == to)
            }
            _ => None,
        };
        match found {
            Some(k) => {
                kept[k] = true;
                let initial = link.initial && internal.links()[k].initial;
                matches.push((link.predicate.as_str(), LinkMatch::Kept, initial));
            }
            None => matches.push((link.predicate.as_str(), LinkMatch::Missing, link.initial)),
        }
    }
    for (link, kept) in internal.links().iter().zip(kept) {
        if !kept {
            matches.push((link.predicate.as_str(), LinkMatch::Extra, link.initial));
        }
    }
    matches
}

/// The most reassignments among look-alikes [`keep_most_links`] tries.
const MAX_REASSIGNMENTS: usize = 720;

/// Among the assignments as good as `partner` by every pair score, the one that keeps the
/// most links: the partners of objects alike in everything a scene keeps but links (equal
/// [`SceneObject`]s, on either side) are exchanged, which no pair score can tell, so which
/// of them the assignment search settled on is a tie-break; links can tell (the red cup IN
/// the cupboard is the one IN it on the other side). Ties in links go to the first in
/// canonical order. Past [`MAX_REASSIGNMENTS`] exchanges the assignment is kept. Returns
/// how the links fare under the assignment kept ([`link_matches`]).
pub(crate) fn keep_most_links<'s>(
    observed: &'s Scene,
    internal: &'s Scene,
    partner: &mut [Option<usize>],
) -> Vec<(&'s str, LinkMatch, bool)> {
    let matches = link_matches(observed, internal, partner);
    if matches.is_empty() {
        return matches;
    }
    // Runs of equal objects (a scene is sorted, so look-alikes are adjacent), on each side.
    let runs = |objects: &[crate::world::SceneObject]| {
        let mut runs = Vec::new();
        let mut start = 0;
        for w in 1..=objects.len() {
            if w == objects.len() || objects[w] != objects[start] {
                if w - start > 1 {
                    runs.push(start..w);
                }
                start = w;
            }
        }
        runs
    };
    let (observed_runs, internal_runs) = (runs(observed.objects()), runs(internal.objects()));
    let count = |r: &std::ops::Range<usize>| (1..=r.len()).try_fold(1usize, |a, f| a.checked_mul(f));
    let total = observed_runs
        .iter()
        .chain(&internal_runs)
        .try_fold(1usize, |acc, r| count(r).and_then(|k| acc.checked_mul(k)))
        .filter(|&t| t <= MAX_REASSIGNMENTS);
    let Some(total) = total.filter(|&t| t > 1) else { return matches };
    // Each observed object's partner by internal place, and the reverse, so that exchanging
    // look-alikes of either side is a permutation of places.
    let base: Vec<Option<usize>> = partner.to_vec();
    let mut best = (unkept(&matches), base.clone(), matches);
    let mut perms: Vec<Vec<usize>> = observed_runs.iter().chain(&internal_runs).map(|r| r.clone().collect()).collect();
    for _ in 1..total {
        for p in perms.iter_mut() {
            if next_permutation(p) {
                break;
            }
        }
        // Apply: observed look-alikes take each other's partners, internal look-alikes each
        // other's observed objects.
        let mut candidate = base.clone();
        for (run, perm) in observed_runs.iter().zip(&perms) {
            for (k, &from) in run.clone().zip(perm) {
                candidate[k] = base[from];
            }
        }
        let mut renamed: Vec<usize> = (0..internal.len()).collect();
        for (run, perm) in internal_runs.iter().zip(&perms[observed_runs.len()..]) {
            for (j, &to) in run.clone().zip(perm) {
                renamed[j] = to;
            }
        }
        for c in candidate.iter_mut() {
            *c = c.map(|j| renamed[j]);
        }
        let matches = link_matches(observed, internal, &candidate);
        let value = unkept(&matches);
        if value < best.0 {
            best = (value, candidate, matches);
        }
    }
    partner.copy_from_slice(&best.1);
    best.2
}

/// How many of the links under an assignment are not kept.
pub(crate) fn unkept(matches: &[(&str, LinkMatch, bool)]) -> usize {
    matches.iter().filter(|(_, m, _)| *m != LinkMatch::Kept).count()
}

/// The best assignment of `m` first-side objects to `n` second-side ones (`n` ≤
/// [`MAX_OBJECTS`]): `pair(i, j)` scores pairing them (`None`: they may not be paired), and
/// every object left without a partner scores `left_over`. With `require_mark`, only
/// assignments with at least one marked pair count, and `None` is returned if there is none.
/// The assignment gives each first-side object its partner, if any; the flag says whether
/// another assignment is exactly as good (the one returned is then the first the search met,
/// which follows the order the objects sort in).
pub(crate) fn best_assignment(
    m: usize,
    n: usize,
    pair: impl Fn(usize, usize) -> Option<PairScore>,
    left_over: (u32, f64),
    require_mark: bool,
) -> Option<(Value, Vec<Option<usize>>, bool)> {
    assert!(n <= MAX_OBJECTS, "assignment over {n} objects; at most {MAX_OBJECTS}");
    let states = 1usize << n;
    let index = |mask: usize, marked: usize| mask * 2 + marked;
    // best[k][state]: the best value after the first k objects; how[k][state] the choice.
    let mut best: Vec<Vec<Option<Value>>> = vec![vec![None; 2 * states]; m + 1];
    let mut how: Vec<Vec<(usize, Option<usize>)>> = vec![vec![(0, None); 2 * states]; m + 1];
    // tied[k][state]: whether two ways reach that value.
    let mut tied: Vec<Vec<bool>> = vec![vec![false; 2 * states]; m + 1];
    best[0][index(0, 0)] = Some(Value::ZERO);
    for i in 0..m {
        for mask in 0..states {
            for marked in 0..2 {
                let from = index(mask, marked);
                let Some(value) = best[i][from] else { continue };
                let tied_from = tied[i][from];
                let mut offer = |to: usize, v: Value, partner: Option<usize>| {
                    if v.better_than(best[i + 1][to]) {
                        best[i + 1][to] = Some(v);
                        how[i + 1][to] = (from, partner);
                        tied[i + 1][to] = tied_from;
                    } else if best[i + 1][to] == Some(v) {
                        tied[i + 1][to] = true;
                    }
                };
                offer(from, value.plus(left_over.0, left_over.1), None);
                for j in (0..n).filter(|j| mask & (1 << j) == 0) {
                    if let Some(score) = pair(i, j) {
                        let to = index(mask | (1 << j), marked | usize::from(score.marked));
                        offer(to, value.plus(score.rank, score.cost), Some(j));
                    }
                }
            }
        }
    }
    let mut answer: Option<(Value, usize)> = None;
    let mut answer_tied = false;
    for mask in 0..states {
        for marked in 0..2 {
            if require_mark && marked == 0 {
                continue;
            }
            let Some(value) = best[m][index(mask, marked)] else { continue };
            let left = n as u32 - mask.count_ones();
            let total = value.plus(left * left_over.0, f64::from(left) * left_over.1);
            if total.better_than(answer.map(|(v, _)| v)) {
                answer = Some((total, index(mask, marked)));
                answer_tied = tied[m][index(mask, marked)];
            } else if answer.map(|(v, _)| v) == Some(total) {
                answer_tied = true;
            }
        }
    }
    let (value, mut state) = answer?;
    let mut partners = vec![None; m];
    for i in (0..m).rev() {
        let (from, partner) = how[i + 1][state];
        partners[i] = partner;
        state = from;
    }
    Some((value, partners, answer_tied))
}

/// The value of one assignment (each first-side object's partner among `n`, if any) under
/// the scores of [`best_assignment`]: what that search sums for it.
pub(crate) fn assignment_value(
    partners: &[Option<usize>],
    n: usize,
    pair: impl Fn(usize, usize) -> Option<PairScore>,
    left_over: (u32, f64),
) -> Value {
    let value = partners.iter().enumerate().fold(Value::ZERO, |value, (k, j)| {
        let (rank, cost) = j.and_then(|j| pair(k, j)).map_or(left_over, |s| (s.rank, s.cost));
        value.plus(rank, cost)
    });
    let left = n as u32 - partners.iter().flatten().count() as u32;
    value.plus(left * left_over.0, f64::from(left) * left_over.1)
}

/// Every assignment of `m` first-side objects to `n` second-side ones whose rank is the
/// least (costs are not looked at), at most `limit` of them: the candidates a description
/// must show when ranks cannot choose, since settling a tie by which assignment comes first
/// would settle it by the order the objects sort in, and so by how their values are spelt.
/// `pair` and `left_over` are as for [`best_assignment`]. Second-side objects that
/// `interchangeable` says are alike in everything are tried once per class (the first one
/// free): exchanging them changes nothing a pair score or a scene shows but links, which
/// [`keep_most_links`] settles. With more than `limit` assignments, the first `limit` in
/// the search's order are returned and the flag is set.
pub(crate) fn least_rank_assignments(
    m: usize,
    n: usize,
    pair: impl Fn(usize, usize) -> Option<PairScore>,
    left_over: u32,
    interchangeable: impl Fn(usize, usize) -> bool,
    limit: usize,
) -> (Vec<Vec<Option<usize>>>, bool) {
    assert!(n <= MAX_OBJECTS, "assignment over {n} objects; at most {MAX_OBJECTS}");
    let states = 1usize << n;
    let ranks: Vec<Vec<Option<u32>>> = (0..m).map(|i| (0..n).map(|j| pair(i, j).map(|s| s.rank)).collect()).collect();
    // rest[i][mask]: the least rank that objects i.. can add when `mask` is taken, counting
    // the second side's objects left over at the end.
    let mut rest = vec![vec![0u32; states]; m + 1];
    for (mask, r) in rest[m].iter_mut().enumerate() {
        *r = (n as u32 - mask.count_ones()) * left_over;
    }
    for i in (0..m).rev() {
        for mask in 0..states {
            let mut least = left_over + rest[i + 1][mask];
            for j in (0..n).filter(|j| mask & (1 << j) == 0) {
                if let Some(rank) = ranks[i][j] {
                    least = least.min(rank + rest[i + 1][mask | (1 << j)]);
                }
            }
            rest[i][mask] = least;
        }
    }
    // A second-side object is tried only if no interchangeable one before it is still free.
    let first_free = |j: usize, mask: usize| (0..j).all(|k| mask & (1 << k) != 0 || !interchangeable(k, j));
    let mut found = Vec::new();
    let mut truncated = false;
    let mut partners = vec![None; m];
    let mut stack: Vec<(usize, usize, usize)> = vec![(0, 0, 0)];
    // Depth-first over (object, taken mask, next choice: 0 = left over, 1 + j = pair j).
    while let Some((i, mask, choice)) = stack.pop() {
        if i == m {
            if found.len() == limit {
                truncated = true;
                break;
            }
            found.push(partners.clone());
            continue;
        }
        let Some((next, partner, to)) = (choice..=n).find_map(|c| {
            if c == 0 {
                return (left_over + rest[i + 1][mask] == rest[i][mask]).then_some((c, None, mask));
            }
            let j = c - 1;
            let rank = ranks[i][j].filter(|_| mask & (1 << j) == 0 && first_free(j, mask))?;
            (rank + rest[i + 1][mask | (1 << j)] == rest[i][mask]).then_some((c, Some(j), mask | (1 << j)))
        }) else {
            continue;
        };
        stack.push((i, mask, next + 1));
        partners[i] = partner;
        stack.push((i + 1, to, 0));
    }
    (found, truncated)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn score(rank: u32, cost: f64) -> Option<PairScore> {
        Some(PairScore { rank, cost, marked: false })
    }

    #[test]
    fn the_best_assignment_ranks_before_it_costs() {
        // Object 0 matches 1 better (rank 0) but dearer; 1 can only go with 0.
        let ranks = [[score(1, 0.0), score(0, 5.0)], [score(0, 0.0), None]];
        let (value, partners, tied) =
            best_assignment(2, 2, |i, j| ranks[i][j], (4, 20.0), false).expect("some assignment");
        assert_eq!(partners, [Some(1), Some(0)]);
        assert_eq!(value, Value { rank: 0, cost: 5.0 });
        assert!(!tied);
        // Two objects equally good for one: a tie, said.
        let (_, _, tied) = best_assignment(1, 2, |_, _| score(0, 0.0), (4, 20.0), false).expect("some");
        assert!(tied);
    }

    #[test]
    fn objects_may_be_left_over_on_either_side() {
        let (value, partners, _) = best_assignment(1, 3, |_, j| score(j as u32, 0.0), (4, 20.0), false).expect("some");
        assert_eq!(partners, [Some(0)]);
        assert_eq!(value, Value { rank: 8, cost: 40.0 });
        let (value, partners, _) = best_assignment(2, 0, |_, _| None, (4, 20.0), false).expect("some");
        assert_eq!(partners, [None, None]);
        assert_eq!(value.rank, 8);
    }

    #[test]
    fn a_required_mark_excludes_unmarked_assignments() {
        let marked =
            |i: usize, j: usize| Some(PairScore { rank: u32::from(i != j), cost: 0.0, marked: i == 1 && j == 0 });
        let (_, partners, _) = best_assignment(2, 2, marked, (4, 20.0), true).expect("a marked one");
        assert_eq!(partners, [Some(1), Some(0)]);
        assert!(best_assignment(1, 1, |_, _| score(0, 0.0), (4, 20.0), true).is_none());
    }

    #[test]
    fn every_least_rank_assignment_is_listed_once_per_class_of_interchangeable_objects() {
        // Observed 0 agrees equally with internal 0 and 1 (rank 1); 2 is a worse match.
        let ranks = [[Some(1), Some(1), Some(3)]];
        let pair = |i: usize, j: usize| ranks[i][j].map(|rank| PairScore { rank, cost: j as f64, marked: false });
        let (all, truncated) = least_rank_assignments(1, 3, pair, 4, |_, _| false, 16);
        // Left-over ranks: the two internal objects without a partner cost 8 each time.
        assert_eq!(all, [vec![Some(0)], vec![Some(1)]]);
        assert!(!truncated);
        let (one, _) = least_rank_assignments(1, 3, pair, 4, |a, b| a + b == 1, 16);
        assert_eq!(one, [vec![Some(0)]]);
        let (cut, truncated) = least_rank_assignments(1, 3, pair, 4, |_, _| false, 1);
        assert_eq!(cut.len(), 1);
        assert!(truncated);
    }

    #[test]
    fn leaving_objects_over_is_listed_when_it_ranks_as_well() {
        // Pairing costs exactly what leaving both over does: both are least.
        let (all, _) = least_rank_assignments(1, 1, |_, _| score(8, 0.0), 4, |_, _| false, 16);
        assert_eq!(all, [vec![None], vec![Some(0)]]);
        let (empty, _) = least_rank_assignments(0, 0, |_, _| None, 4, |_, _| false, 16);
        assert_eq!(empty, [Vec::<Option<usize>>::new()]);
    }
}

//! Parallel work over spans of unequal length: the rows of a chunk of
//! particles own a contiguous, variable-length span of a per-entry array
//! (the neighbour list's entries, the pair forces of their upper halves),
//! which `par_chunks_mut` cannot cut. The spans are fixed by the data, not
//! by the thread count, so what each one computes never depends on it.

/// Call `f(c, span, &mut each[c])` for every chunk `c` in
/// `0..each.len()`, where chunk `c` owns `data[at(c) - at(0) .. at(c + 1) -
/// at(0)]` (`at` non-decreasing, `at(each.len()) - at(0) == data.len()`)
/// and `each[c]` (its own accumulator; `()` for none). With `parallel`, the
/// chunks run on the rayon pool (split in halves, without allocating);
/// otherwise in order on the calling thread.
pub fn for_each_span<T: Send, S: Send>(
    data: &mut [T],
    each: &mut [S],
    at: &(impl Fn(usize) -> usize + Sync),
    parallel: bool,
    f: &(impl Fn(usize, &mut [T], &mut S) + Sync),
) {
    let chunks = each.len();
    if chunks == 0 {
        return;
    }
    debug_assert_eq!(at(chunks) - at(0), data.len());
    if parallel {
        split(data, each, 0, at, f);
    } else {
        let mut rest = data;
        for (c, s) in each.iter_mut().enumerate() {
            let (span, tail) = rest.split_at_mut(at(c + 1) - at(c));
            f(c, span, s);
            rest = tail;
        }
    }
}

/// Chunks `lo..lo + each.len()` over `data`, which starts at `at(lo)`.
fn split<T: Send, S: Send>(
    data: &mut [T],
    each: &mut [S],
    lo: usize,
    at: &(impl Fn(usize) -> usize + Sync),
    f: &(impl Fn(usize, &mut [T], &mut S) + Sync),
) {
    if each.len() == 1 {
        f(lo, data, &mut each[0]);
        return;
    }
    let half = each.len() / 2;
    let mid = lo + half;
    let (left, right) = data.split_at_mut(at(mid) - at(lo));
    let (el, er) = each.split_at_mut(half);
    rayon::join(
        || split(left, el, lo, at, f),
        || split(right, er, mid, at, f),
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    #[test]
    fn every_span_is_visited_once_with_its_own_elements() {
        // Spans of lengths 3, 0, 5, 1 over 9 elements, starting at 10.
        let bounds = [10usize, 13, 13, 18, 19];
        for parallel in [false, true] {
            let mut data: Vec<usize> = (0..9).collect();
            let seen = Mutex::new(Vec::new());
            let mut sums = [0usize; 4];
            for_each_span(
                &mut data,
                &mut sums,
                &|c| bounds[c],
                parallel,
                &|c, span, sum| {
                    seen.lock().unwrap().push((c, span.to_vec()));
                    span.iter_mut().for_each(|x| *x += 100 * (c + 1));
                    *sum = span.len();
                },
            );
            assert_eq!(sums, [3, 0, 5, 1]);
            let mut seen = seen.into_inner().unwrap();
            seen.sort();
            assert_eq!(
                seen,
                vec![
                    (0, vec![0, 1, 2]),
                    (1, vec![]),
                    (2, vec![3, 4, 5, 6, 7]),
                    (3, vec![8]),
                ]
            );
            assert_eq!(data, vec![100, 101, 102, 303, 304, 305, 306, 307, 408]);
        }
    }
}

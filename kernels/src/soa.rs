//! Structure-of-arrays chunks: a batch is a list of chunks, each a `#[repr(C)]` block of lane
//! vectors (one per quantity). A genome's state is sub-lane `l % W` of chunk `l / W` in every
//! quantity. These helpers move single lanes between chunks: they run when a batch is
//! loaded or compacted, never inside a step.

use crate::lane::Lane;

/// Copy sub-lane `from_sub` of every quantity in `src` into sub-lane `to_sub` of `dst`.
pub fn copy_lane<L: Lane>(dst: &mut [L], to_sub: usize, src: &[L], from_sub: usize) {
    debug_assert_eq!(dst.len(), src.len());
    for (d, s) in dst.iter_mut().zip(src) {
        *d = d.replace(to_sub, s.extract(from_sub));
    }
}

/// Move lane `from` to lane `to` within one flat SoA array of `stride` lane vectors per chunk.
pub fn move_lane<L: Lane>(data: &mut [L], stride: usize, from: usize, to: usize) {
    let w = L::WIDTH;
    let (fc, fs, tc, ts) = (from / w, from % w, to / w, to % w);
    if fc == tc {
        let chunk = &mut data[fc * stride..(fc + 1) * stride];
        for v in chunk.iter_mut() {
            *v = v.replace(ts, v.extract(fs));
        }
    } else {
        let (lo, hi) = data.split_at_mut(fc.max(tc) * stride);
        let (a, b) = (&mut lo[fc.min(tc) * stride..(fc.min(tc) + 1) * stride], &mut hi[..stride]);
        if fc < tc {
            copy_lane(b, ts, a, fs)
        } else {
            copy_lane(a, ts, b, fs)
        }
    }
}

/// Number of chunks needed for `lanes` lanes.
pub fn chunks_for<L: Lane>(lanes: usize) -> usize {
    lanes.div_ceil(L::WIDTH)
}

//! Structure-of-arrays chunks: a batch is a list of chunks, each a `#[repr(C)]` block of lane
//! vectors (one per quantity). A genome's state is sub-lane `l % W` of chunk `l / W` in every
//! quantity. These helpers move single lanes between chunks: they run when a batch is
//! loaded or compacted, never inside a step.

use crate::lane::Lane;

/// Move lane `from` to lane `to` within one flat SoA array of `stride` lane vectors per chunk.
pub fn move_lane<L: Lane>(data: &mut [L], stride: usize, from: usize, to: usize) {
    let w = L::WIDTH;
    let (fc, fs, tc, ts) = (from / w, from % w, to / w, to % w);
    // Lane vectors are plain arrays of f32 (or f64) values: move the scalars directly.
    if core::mem::size_of::<L>() == 4 * w {
        let scalars: &mut [f32] = bytemuck::cast_slice_mut(data);
        for v in 0..stride {
            scalars[(tc * stride + v) * w + ts] = scalars[(fc * stride + v) * w + fs];
        }
    } else {
        let scalars: &mut [f64] = bytemuck::cast_slice_mut(data);
        for v in 0..stride {
            scalars[(tc * stride + v) * w + ts] = scalars[(fc * stride + v) * w + fs];
        }
    }
}

/// Write one lane's scalar values (`values.len()` == stride) into lane `lane`.
pub fn write_lane<L: Lane>(data: &mut [L], stride: usize, lane: usize, values: &[f32]) {
    let w = L::WIDTH;
    let (c, i) = (lane / w, lane % w);
    debug_assert_eq!(values.len(), stride);
    if core::mem::size_of::<L>() == 4 * w {
        let scalars: &mut [f32] = bytemuck::cast_slice_mut(data);
        for (v, x) in values.iter().enumerate() {
            scalars[(c * stride + v) * w + i] = *x;
        }
    } else {
        let scalars: &mut [f64] = bytemuck::cast_slice_mut(data);
        for (v, x) in values.iter().enumerate() {
            scalars[(c * stride + v) * w + i] = *x as f64;
        }
    }
}

//! One lane abstraction for every kernel: `f32` (scalar), `wide::f32x8`, `wide::f32x16`, and
//! `f64` (the high-precision reference used by the convergence tests).
//!
//! Only operations that IEEE 754 rounds exactly (add, sub, mul, div, sqrt, compare, select) are
//! exposed, so the same kernel source gives the same bits at every width. No fused multiply-add
//! is ever requested; rustc/LLVM never contracts `a * b + c` on its own, so `target-cpu=native`
//! does not change results either. Transcendentals live in [`crate::math`], built from these.

use core::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};
use wide::{f32x16, f32x8, Select};

/// A SIMD lane type: `WIDTH` independent values advanced by the same instructions.
pub trait Lane:
    Copy
    + bytemuck::Pod
    + Send
    + Sync
    + 'static
    + core::fmt::Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
{
    /// Number of independent values in one lane vector.
    const WIDTH: usize;
    /// Per-value boolean of the same width.
    type Mask: Copy;
    /// One value of a lane vector (`f32`, or `f64` for the reference lane); a slice of lane
    /// vectors can be viewed as a slice of `WIDTH` times as many of these (bytemuck).
    type Elem: bytemuck::Pod + Into<f64>;

    fn splat(v: f64) -> Self;
    fn zero() -> Self {
        Self::splat(0.0)
    }
    fn one() -> Self {
        Self::splat(1.0)
    }
    /// Value of sub-lane `i` as f64 (for tests and output; never in a hot loop).
    fn extract(self, i: usize) -> f64;
    /// Set sub-lane `i` (used when loading per-genome parameters, outside the hot loop).
    fn replace(self, i: usize, v: f64) -> Self;

    fn lt(self, o: Self) -> Self::Mask;
    fn gt(self, o: Self) -> Self::Mask;
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    fn not(a: Self::Mask) -> Self::Mask;
    fn any(a: Self::Mask) -> bool;
    /// Bit `i` set when value `i` of the mask is true.
    fn mask_bits(a: Self::Mask) -> u32;
    /// `m ? a : b`, per value.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    fn sqrt(self) -> Self;
    /// 2^k for integral k in [-126, 127] (exact, by building the exponent bits).
    fn pow2i(k: Self) -> Self;
    /// Whether each value is finite (not NaN, not infinite).
    fn is_finite(self) -> Self::Mask;

    // Derived operations, defined once here so every width computes them identically.
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Self::select(self.gt(o), self, o)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        Self::select(self.lt(o), self, o)
    }
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        self.max(lo).min(hi)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Self::select(self.lt(Self::zero()), -self, self)
    }
    /// Mask as 1.0 / 0.0.
    #[inline(always)]
    fn from_mask(m: Self::Mask) -> Self {
        Self::select(m, Self::one(), Self::zero())
    }
}

macro_rules! impl_scalar {
    ($t:ty, $bits:ty, $bias:expr, $shift:expr) => {
        impl Lane for $t {
            const WIDTH: usize = 1;
            type Mask = bool;
            type Elem = $t;
            #[inline(always)]
            fn splat(v: f64) -> Self {
                v as $t
            }
            fn extract(self, _i: usize) -> f64 {
                self as f64
            }
            fn replace(self, _i: usize, v: f64) -> Self {
                v as $t
            }
            #[inline(always)]
            fn lt(self, o: Self) -> bool {
                self < o
            }
            #[inline(always)]
            fn gt(self, o: Self) -> bool {
                self > o
            }
            #[inline(always)]
            fn and(a: bool, b: bool) -> bool {
                a & b
            }
            #[inline(always)]
            fn or(a: bool, b: bool) -> bool {
                a | b
            }
            #[inline(always)]
            fn not(a: bool) -> bool {
                !a
            }
            #[inline(always)]
            fn mask_bits(a: bool) -> u32 {
                a as u32
            }
            #[inline(always)]
            fn any(a: bool) -> bool {
                a
            }
            #[inline(always)]
            fn select(m: bool, a: Self, b: Self) -> Self {
                if m {
                    a
                } else {
                    b
                }
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                <$t>::sqrt(self)
            }
            #[inline(always)]
            fn pow2i(k: Self) -> Self {
                <$t>::from_bits(((k as i64 + $bias) as $bits) << $shift)
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
        }
    };
}
impl_scalar!(f32, u32, 127, 23);
impl_scalar!(f64, u64, 1023, 52);

macro_rules! impl_wide {
    ($t:ty, $n:expr, $i:ty) => {
        impl Lane for $t {
            const WIDTH: usize = $n;
            type Mask = $t;
            type Elem = f32;
            #[inline(always)]
            fn splat(v: f64) -> Self {
                <$t>::splat(v as f32)
            }
            fn extract(self, i: usize) -> f64 {
                self.to_array()[i] as f64
            }
            fn replace(self, i: usize, v: f64) -> Self {
                let mut a = self.to_array();
                a[i] = v as f32;
                <$t>::from(a)
            }
            #[inline(always)]
            fn lt(self, o: Self) -> Self {
                self.simd_lt(o)
            }
            #[inline(always)]
            fn gt(self, o: Self) -> Self {
                self.simd_gt(o)
            }
            #[inline(always)]
            fn and(a: Self, b: Self) -> Self {
                a & b
            }
            #[inline(always)]
            fn or(a: Self, b: Self) -> Self {
                a | b
            }
            #[inline(always)]
            fn not(a: Self) -> Self {
                a ^ <$t>::from_bits(<$i>::splat(u32::MAX))
            }
            #[inline(always)]
            fn any(a: Self) -> bool {
                a.any()
            }
            #[inline(always)]
            fn mask_bits(a: Self) -> u32 {
                a.to_bitmask() as u32
            }
            #[inline(always)]
            fn select(m: Self, a: Self, b: Self) -> Self {
                Select::select(m, a, b)
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                <$t>::sqrt(self)
            }
            #[inline(always)]
            fn pow2i(k: Self) -> Self {
                // (k + 127) * 2^23 is an exact integer-valued float; convert and reinterpret.
                let biased = (k + <$t>::splat(127.0)).round_int();
                <$t>::from_bits(bytemuck::cast::<_, $i>(biased << 23))
            }
            #[inline(always)]
            fn is_finite(self) -> Self {
                <$t>::is_finite(self)
            }
        }
    };
}
impl_wide!(f32x8, 8, wide::u32x8);
impl_wide!(f32x16, 16, wide::u32x16);

/// The widest lane type this build can run natively: f32x16 where AVX-512 is enabled at
/// compile time, f32x8 otherwise.
#[cfg(target_feature = "avx512f")]
pub type Widest = f32x16;
#[cfg(not(target_feature = "avx512f"))]
pub type Widest = f32x8;

//! Exact rational numbers with checked arithmetic.
//!
//! Every coefficient in the expression DAG is a reduced fraction `num / den` with `den > 0`
//! stored in `i128`. Arithmetic is checked: an overflow is reported as
//! [`ExprError::Overflow`](super::ExprError::Overflow), never wrapped or rounded to a float.

use std::cmp::Ordering;
use std::fmt;

/// A reduced fraction `num / den`, `den > 0`, `gcd(num, den) = 1`.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub struct Rational {
    num: i128,
    den: i128,
}

/// Arithmetic overflowed `i128`.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Overflow;

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    // Coefficients are nearly always small: Euclid in 64 bits, where division is one
    // instruction (128-bit division is a library call).
    if let (Ok(mut x), Ok(mut y)) = (u64::try_from(a), u64::try_from(b)) {
        while y != 0 {
            let t = x % y;
            x = y;
            y = t;
        }
        return i128::from(x);
    }
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Rational {
    /// Zero.
    pub const ZERO: Rational = Rational { num: 0, den: 1 };
    /// One.
    pub const ONE: Rational = Rational { num: 1, den: 1 };
    /// Minus one.
    pub const MINUS_ONE: Rational = Rational { num: -1, den: 1 };

    /// The integer `n`.
    pub const fn int(n: i128) -> Rational {
        Rational { num: n, den: 1 }
    }

    /// `num / den`, reduced. Fails on a zero denominator or overflow (`i128::MIN`).
    pub fn new(num: i128, den: i128) -> Result<Rational, Overflow> {
        if den == 0 || num == i128::MIN || den == i128::MIN {
            return Err(Overflow);
        }
        if den == 1 {
            return Ok(Rational { num, den });
        }
        let g = gcd(num, den).max(1);
        let (mut n, mut d) = (num / g, den / g);
        if d < 0 {
            n = -n;
            d = -d;
        }
        Ok(Rational { num: n, den: d })
    }

    /// Numerator (carries the sign).
    pub fn numer(self) -> i128 {
        self.num
    }
    /// Denominator (positive).
    pub fn denom(self) -> i128 {
        self.den
    }
    /// Is this zero?
    pub fn is_zero(self) -> bool {
        self.num == 0
    }
    /// Is this one?
    pub fn is_one(self) -> bool {
        self.num == 1 && self.den == 1
    }
    /// Is this negative?
    pub fn is_negative(self) -> bool {
        self.num < 0
    }
    /// Is this an integer?
    pub fn is_integer(self) -> bool {
        self.den == 1
    }

    /// `-self`.
    pub fn checked_neg(self) -> Result<Rational, Overflow> {
        Ok(Rational {
            num: self.num.checked_neg().ok_or(Overflow)?,
            den: self.den,
        })
    }

    /// `|self|`.
    pub fn abs(self) -> Rational {
        Rational {
            num: self.num.abs(),
            den: self.den,
        }
    }

    /// `self + o`.
    pub fn checked_add(self, o: Rational) -> Result<Rational, Overflow> {
        if self.den == o.den {
            return Rational::new(self.num.checked_add(o.num).ok_or(Overflow)?, self.den);
        }
        let g = gcd(self.den, o.den);
        let a = self.num.checked_mul(o.den / g).ok_or(Overflow)?;
        let b = o.num.checked_mul(self.den / g).ok_or(Overflow)?;
        let d = (self.den / g).checked_mul(o.den).ok_or(Overflow)?;
        Rational::new(a.checked_add(b).ok_or(Overflow)?, d)
    }

    /// `self - o`.
    pub fn checked_sub(self, o: Rational) -> Result<Rational, Overflow> {
        self.checked_add(o.checked_neg()?)
    }

    /// `self * o`.
    pub fn checked_mul(self, o: Rational) -> Result<Rational, Overflow> {
        if self.den == 1 && o.den == 1 {
            let n = self.num.checked_mul(o.num).ok_or(Overflow)?;
            return Rational::new(n, 1);
        }
        let g1 = gcd(self.num, o.den).max(1);
        let g2 = gcd(o.num, self.den).max(1);
        let n = (self.num / g1).checked_mul(o.num / g2).ok_or(Overflow)?;
        let d = (self.den / g2).checked_mul(o.den / g1).ok_or(Overflow)?;
        Rational::new(n, d)
    }

    /// `1 / self`; fails for zero.
    pub fn recip(self) -> Result<Rational, Overflow> {
        Rational::new(self.den, self.num)
    }

    /// `self / o`; fails for `o = 0`.
    pub fn checked_div(self, o: Rational) -> Result<Rational, Overflow> {
        self.checked_mul(o.recip()?)
    }

    /// `self^e` for an integer exponent (`0^negative` fails).
    pub fn pow(self, e: i32) -> Result<Rational, Overflow> {
        let mut base = if e < 0 { self.recip()? } else { self };
        let mut k = e.unsigned_abs();
        let mut acc = Rational::ONE;
        while k > 0 {
            if k & 1 == 1 {
                acc = acc.checked_mul(base)?;
            }
            k >>= 1;
            if k > 0 {
                base = base.checked_mul(base)?;
            }
        }
        Ok(acc)
    }

    /// Nearest `f64` (exact for integers below 2^53 and for dyadic fractions).
    pub fn to_f64(self) -> f64 {
        self.num as f64 / self.den as f64
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Rational {
    fn cmp(&self, o: &Self) -> Ordering {
        // Compare a/b with c/d, b, d > 0, without overflow: widen through checked products,
        // falling back to f64 only when both products overflow (never for coefficients that
        // arise in practice; the order is used for printing, not for arithmetic).
        match (self.num.checked_mul(o.den), o.num.checked_mul(self.den)) {
            (Some(a), Some(b)) => a.cmp(&b),
            _ => self.to_f64().total_cmp(&o.to_f64()),
        }
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduces_and_normalizes_sign() {
        let r = Rational::new(6, -4).unwrap();
        assert_eq!((r.numer(), r.denom()), (-3, 2));
    }

    #[test]
    fn arithmetic_is_exact() {
        let a = Rational::new(1, 3).unwrap();
        let b = Rational::new(1, 6).unwrap();
        assert_eq!(a.checked_add(b).unwrap(), Rational::new(1, 2).unwrap());
        assert_eq!(a.checked_mul(b).unwrap(), Rational::new(1, 18).unwrap());
        assert_eq!(a.checked_div(b).unwrap(), Rational::int(2));
        assert_eq!(b.pow(-2).unwrap(), Rational::int(36));
    }

    #[test]
    fn overflow_is_an_error_not_a_wrap() {
        let big = Rational::int(i128::MAX / 2 + 1);
        assert_eq!(big.checked_add(big), Err(Overflow));
        assert_eq!(big.checked_mul(Rational::int(3)), Err(Overflow));
        assert_eq!(Rational::int(2).pow(200), Err(Overflow));
        assert_eq!(Rational::ZERO.recip(), Err(Overflow));
    }
}

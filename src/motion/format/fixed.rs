//! Fixed-decimal numbers, the bulk of every output: a long program's files are millions
//! of them (the 1,000-cut panel's ROS 2 message 8.5 million, its `.traj` 9 million).
//!
//! A number `x` with `d` decimals is `n = round(x · 10^d)` (the product in `f64`, rounded
//! half away from zero), written as its digits with the point `d` from the right, a `-`
//! when `n < 0` (so never `-0`), and `NaN`, `inf`, `-inf` for non-finite values. Where
//! `|x · 10^d|` reaches 9·10^15 (no longer an exact integer in `f64`) or `d` exceeds 15,
//! the standard formatter writes it (`{:.d}`, which rounds the exact binary value). These
//! are the bytes carvec has always written (the tests keep the formatter they came from
//! as the reference). [`push_fixed_bytes`], which the sample rows and the ROS 2 points
//! go through, makes the digits eight at a time in the lanes of one `u64` (no division
//! loop) and stores them eight bytes at a time straight into room appended to the buffer,
//! which is then cut to length; the rounding is done without a library call.
//!
//! [`push_fixed_bytes`] appends to a byte buffer (the row writers' chunks, written to the
//! file as they are); [`push_fixed`] to a `String` (headers, robot programs' lines).

use std::fmt::Write as _;

/// Powers of ten that fit the integer path.
const POW10: [u64; 16] = [
    1,
    10,
    100,
    1_000,
    10_000,
    100_000,
    1_000_000,
    10_000_000,
    100_000_000,
    1_000_000_000,
    10_000_000_000,
    100_000_000_000,
    1_000_000_000_000,
    10_000_000_000_000,
    100_000_000_000_000,
    1_000_000_000_000_000,
];

/// The scaled values below this are exact integers in `f64` (2^53 is about 9.007·10^15).
const EXACT: f64 = 9.0e15;

/// Bytes a number is written into before it is cut to length: a sign, at most 16 digits
/// and the point, and room for the last eight-byte store.
const BLOCK: usize = 32;

/// `x · 10^d` rounded half away from zero as a sign and magnitude, when the integer path
/// applies (`d` ≤ 15, `|x · 10^d|` < 9·10^15, `x` finite).
#[inline]
fn scaled(x: f64, d: usize) -> Option<(bool, u64)> {
    let y = x * *POW10.get(d)? as f64;
    // `<` is false for NaN and the infinities too. Below 2^53 `y` truncates exactly and `y - t` is exact, so this
    // is `f64::round` (half away from zero) without its library call.
    if y.abs() < EXACT {
        let t = y as i64;
        let f = y - t as f64;
        let n = t + i64::from(f >= 0.5) - i64::from(f <= -0.5);
        Some((n < 0, n.unsigned_abs()))
    } else {
        None
    }
}

/// The eight decimal digits of `n` (< 10^8, zero-padded), most significant first, as
/// ASCII: split into halves, quarters and single digits in the lanes of one `u64` (a
/// multiplication by a reciprocal and a shift per split, exact for these ranges; tested
/// over every lane value), then `'0'` added to every byte.
#[inline(always)]
fn eight_digits(n: u64) -> [u8; 8] {
    // Two 32-bit lanes of four digits: the first four in the low lane.
    let v = (n / 10_000) | ((n % 10_000) << 32);
    // Four 16-bit lanes of two digits: `x / 100 = (x * 10486) >> 20` for x < 10^4.
    let hi = ((v * 10_486) >> 20) & 0x0000_007f_0000_007f;
    let v = hi | ((v - hi * 100) << 16);
    // Eight bytes of one digit: `x / 10 = (x * 103) >> 10` for x < 100.
    let hi = ((v * 103) >> 10) & 0x000f_000f_000f_000f;
    let v = hi | ((v - hi * 10) << 8);
    (v + 0x3030_3030_3030_3030).to_le_bytes()
}

/// `m / 10^d` and `m % 10^d` (`d` ≤ 15), each division by a constant.
#[inline(always)]
fn split(m: u64, d: usize) -> (u64, u64) {
    macro_rules! by {
        ($p:expr) => {
            (m / $p, m % $p)
        };
    }
    match d {
        0 => (m, 0),
        1 => by!(10),
        2 => by!(100),
        3 => by!(1_000),
        4 => by!(10_000),
        5 => by!(100_000),
        6 => by!(1_000_000),
        7 => by!(10_000_000),
        8 => by!(100_000_000),
        9 => by!(1_000_000_000),
        10 => by!(10_000_000_000),
        11 => by!(100_000_000_000),
        12 => by!(1_000_000_000_000),
        13 => by!(10_000_000_000_000),
        14 => by!(100_000_000_000_000),
        _ => by!(1_000_000_000_000_000),
    }
}

/// Writes the `n` (1 to 16) last digits of `v` (< 10^16), zero-padded, at `block[i..]`,
/// eight bytes at a time (the digits shifted down so that the last store ends at
/// `i + n`); a store may leave bytes after `i + n`, which later stores overwrite or the
/// caller cuts. Only stores: nothing written is read back (a load across several
/// stores stalls the store forwarding, which made an earlier version slow).
#[inline(always)]
fn put_last(block: &mut [u8; BLOCK], i: usize, v: u64, n: usize) {
    let word = |v: u64, keep: usize| u64::from_le_bytes(eight_digits(v)) >> (8 * (8 - keep));
    if n <= 8 {
        block[i..i + 8].copy_from_slice(&word(v, n).to_le_bytes());
    } else {
        block[i..i + 8].copy_from_slice(&word(v / 100_000_000, n - 8).to_le_bytes());
        block[i + n - 8..i + n].copy_from_slice(&eight_digits(v % 100_000_000));
    }
}

/// Writes `-`, the digits of `m` with the point `d` from the right (at least one digit
/// before it) into the start of `block`, left to right; returns the length.
#[inline(always)]
fn render(neg: bool, m: u64, d: usize, block: &mut [u8; BLOCK]) -> usize {
    let (int, frac) = split(m, d);
    // The sign's byte is the first digit's when there is no sign.
    block[0] = b'-';
    let i = usize::from(neg);
    // Most numbers written are angles, quaternions, metres and speeds below 10 with
    // 6 or 9 decimals: one integer digit, and the fraction in one eight-digit word (and
    // a digit before it at 9 decimals).
    if int < 10 && (1..=9).contains(&d) {
        block[i] = b'0' + int as u8;
        block[i + 1] = b'.';
        if d == 9 {
            block[i + 2] = b'0' + (frac / 100_000_000) as u8;
            block[i + 3..i + 11].copy_from_slice(&eight_digits(frac % 100_000_000));
        } else {
            let word = u64::from_le_bytes(eight_digits(frac)) >> (8 * (8 - d));
            block[i + 2..i + 10].copy_from_slice(&word.to_le_bytes());
        }
        return i + 2 + d;
    }
    render_long(i, int, frac, d, block)
}

/// [`render`] of a number with more than one integer digit, or more than nine or no
/// decimals, after the sign (`i` its length).
#[inline(always)]
fn render_long(mut i: usize, int: u64, frac: u64, d: usize, block: &mut [u8; BLOCK]) -> usize {
    let int_digits = int.checked_ilog10().map_or(1, |l| l as usize + 1);
    put_last(block, i, int, int_digits);
    i += int_digits;
    if d > 0 {
        block[i] = b'.';
        put_last(block, i + 1, frac, d);
        i += 1 + d;
    }
    i
}

/// What the integer path does not write: non-finite values, huge ones, more than 15
/// decimals.
#[cold]
fn push_other(out: &mut String, x: f64, decimals: u32) {
    if x.is_nan() {
        out.push_str("NaN");
    } else if x.is_infinite() {
        out.push_str(if x > 0.0 { "inf" } else { "-inf" });
    } else {
        let _ = write!(out, "{:.*}", decimals as usize, x);
    }
}

/// Appends `x` with exactly `decimals` decimals to a byte buffer; never writes `-0`;
/// `NaN`, `inf`, `-inf` for non-finite values.
#[inline]
pub fn push_fixed_bytes(out: &mut Vec<u8>, x: f64, decimals: u32) {
    let d = decimals as usize;
    match scaled(x, d) {
        Some((neg, m)) => {
            // Room appended (a store of fixed size), the number written into it in place,
            // then cut to its length.
            let at = out.len();
            out.extend_from_slice(&[0; BLOCK]);
            let block: &mut [u8; BLOCK] = (&mut out[at..]).try_into().expect("the room appended");
            let len = render(neg, m, d, block);
            out.truncate(at + len);
        }
        None => {
            let mut s = String::new();
            push_other(&mut s, x, decimals);
            out.extend_from_slice(s.as_bytes());
        }
    }
}

/// Appends `x` with exactly `decimals` decimals; never writes `-0`; `NaN`, `inf`, `-inf`
/// for non-finite values. The same bytes as [`push_fixed_bytes`]; a `String` cannot
/// take stores in place (safely), so its digits are `itoa`'s, pushed as strings, which
/// measured faster here than [`render`] into a stack block and a UTF-8 check.
pub fn push_fixed(out: &mut String, x: f64, decimals: u32) {
    let d = decimals as usize;
    let Some((neg, m)) = scaled(x, d) else {
        return push_other(out, x, decimals);
    };
    if neg {
        out.push('-');
    }
    let mut digits = itoa::Buffer::new();
    let all = digits.format(m);
    if d == 0 {
        out.push_str(all);
    } else if all.len() > d {
        let (int, frac) = all.split_at(all.len() - d);
        out.push_str(int);
        out.push('.');
        out.push_str(frac);
    } else {
        out.push_str("0.");
        out.push_str(&ZEROS[..d - all.len()]);
        out.push_str(all);
    }
}

/// Zeros to pad a fraction with.
const ZEROS: &str = "000000000000000";

/// `x` with `decimals` decimals, as [`push_fixed`] writes it.
pub fn fixed(x: f64, decimals: u32) -> String {
    let mut s = String::new();
    push_fixed(&mut s, x, decimals);
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The bytes carvec wrote every file with before (`f64::round` of the product, the
    /// integer part and the zero-padded fraction), spelt with `format!` as the reference.
    fn before(x: f64, decimals: u32) -> String {
        let d = decimals as usize;
        if d >= POW10.len() {
            return format!("{:.*}", d, x);
        }
        let scaled = (x * POW10[d] as f64).round();
        if !scaled.is_finite() || scaled.abs() >= 9.0e15 {
            return match x {
                x if x.is_nan() => "NaN".into(),
                x if x.is_infinite() => (if x > 0.0 { "inf" } else { "-inf" }).into(),
                x => format!("{:.*}", d, x),
            };
        }
        let n = scaled as i64;
        let (sign, m, p) = (if n < 0 { "-" } else { "" }, n.unsigned_abs(), POW10[d]);
        if d == 0 {
            format!("{sign}{m}")
        } else {
            format!("{sign}{}.{:0w$}", m / p, m % p, w = d)
        }
    }

    /// Both writers' text for `x`, checked equal to each other and to [`before`].
    fn check(x: f64, d: u32) -> Result<String, TestCaseError> {
        let text = fixed(x, d);
        let mut bytes = Vec::new();
        push_fixed_bytes(&mut bytes, x, d);
        prop_assert_eq!(
            &text,
            &before(x, d),
            "x = {:e} ({:?}), {} decimals",
            x,
            x,
            d
        );
        prop_assert_eq!(text.as_bytes(), &bytes[..]);
        Ok(text)
    }

    /// Where `{:.d}` of the exact binary value may round the other way than the product
    /// does: the scaled value within a millionth of a tie.
    fn near_tie(x: f64, d: u32) -> bool {
        let y = (x * 10f64.powi(d as i32)).abs();
        (y.fract() - 0.5).abs() < 1e-6 * y.max(1.0)
    }

    #[test]
    fn fixed_decimals() {
        assert_eq!(fixed(0.0, 3), "0.000");
        assert_eq!(fixed(-0.0, 3), "0.000");
        assert_eq!(fixed(-0.0004, 3), "0.000");
        assert_eq!(fixed(-0.0006, 3), "-0.001");
        assert_eq!(fixed(1.25, 1), "1.3");
        assert_eq!(fixed(-12.5e-6, 6), "-0.000013");
        assert_eq!(fixed(123.456789, 6), "123.456789");
        assert_eq!(fixed(7.0, 0), "7");
        assert_eq!(fixed(-7.5, 0), "-8");
        assert_eq!(fixed(f64::NAN, 6), "NaN");
        assert_eq!(fixed(f64::INFINITY, 6), "inf");
        assert_eq!(fixed(f64::NEG_INFINITY, 6), "-inf");
        assert_eq!(fixed(1e300, 2).len(), 304);
        assert_eq!(fixed(0.1, 20), format!("{:.20}", 0.1));
        assert_eq!(fixed(-1234567.0000005, 6), "-1234567.000001");
        assert_eq!(fixed(0.000000001, 9), "0.000000001");
        assert_eq!(fixed(-0.999999999, 9), "-0.999999999");
        assert_eq!(
            fixed(8_999_999.999_999, 9),
            format!("{:.9}", 8_999_999.999_999)
        );
        assert_eq!(fixed(0.5, 15), "0.500000000000000");
        let mut bytes = b"a ".to_vec();
        push_fixed_bytes(&mut bytes, -2.6185, 3);
        push_fixed_bytes(&mut bytes, f64::NAN, 3);
        assert_eq!(bytes, b"a -2.619NaN");
    }

    #[test]
    fn the_lane_splits_are_exact() {
        // Every value a lane holds: x < 10^4 for the division by 100, x < 100 by 10.
        for x in 0u64..10_000 {
            assert_eq!((x * 10_486) >> 20, x / 100, "{x}");
        }
        for x in 0u64..100 {
            assert_eq!((x * 103) >> 10, x / 10, "{x}");
        }
        for n in [0, 7, 12_345_678, 99_999_999, 10_000_000, 40_302_010] {
            assert_eq!(eight_digits(n), *format!("{n:08}").as_bytes(), "{n}");
        }
        for (d, p) in POW10.iter().enumerate() {
            let m = 8_999_999_999_999_999u64;
            assert_eq!(split(m, d), (m / p, m % p));
        }
    }

    #[test]
    fn every_edge_as_before() {
        let mut xs = vec![
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            9.0e15,
            -9.0e15,
            8.999_999_999_999_998e15,
        ];
        // Ties and their neighbours at every decimal count.
        for d in 0..=15 {
            let q = 10f64.powi(-d);
            for k in [0.5, 1.5, 2.5, 12.5, 999.5, 123_456.5] {
                let x = k * q;
                xs.extend([x, -x, x.next_up(), x.next_down(), -x.next_up()]);
            }
        }
        for &x in &xs {
            for d in 0..=17 {
                check(x, d).unwrap();
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]

        #[test]
        fn any_bits_as_before(bits in any::<u64>(), d in 0u32..=17) {
            check(f64::from_bits(bits), d)?;
        }

        #[test]
        fn sample_sized_numbers_as_before(x in -20.0f64..20.0, d in 0u32..=12) {
            let text = check(x, d)?;
            // Away from a tie the product rounds as the exact value does.
            if !near_tie(x, d) {
                let std = format!("{:.*}", d as usize, x);
                // `{:.d}` writes `-0.000` where carvec writes `0.000`.
                let std = match std.strip_prefix('-') {
                    Some(zero) if zero.bytes().all(|b| b == b'0' || b == b'.') => zero.to_string(),
                    _ => std,
                };
                prop_assert_eq!(text, std);
            }
        }

        #[test]
        fn ties_as_before(k in -10_000_000i64..10_000_000, d in 0u32..=12, ulps in -3i64..=3) {
            // k + 1/2 units of the last decimal, and a few floats either side.
            let x = (k as f64 + 0.5) / 10f64.powi(d as i32);
            let x = f64::from_bits((x.to_bits() as i64 + ulps) as u64);
            check(x, d)?;
        }

        #[test]
        fn wide_magnitudes_as_before(m in -1.0f64..1.0, e in -30i32..20, d in 0u32..=15) {
            check(m * 10f64.powi(e), d)?;
        }
    }
}

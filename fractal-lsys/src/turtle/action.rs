//! The dense table from a symbol to the turtle command it triggers.
//!
//! Built once per turtle; interpretation then costs one array load per ASCII symbol (a short
//! linear search for the rare non-ASCII ones).

use crate::SymbolSlice;

/// What the turtle does for one symbol.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Action {
    /// Not a turtle command (a grammar variable): nothing happens.
    Ignore,
    /// Move forward drawing a segment (`F` and the draw set).
    Draw,
    /// Move forward without drawing (`f` and the move set).
    Move,
    /// `+`: turn left, `R_U(δ)`.
    TurnLeft,
    /// `-`: turn right, `R_U(-δ)`.
    TurnRight,
    /// `&`: pitch down, `R_L(δ)`.
    PitchDown,
    /// `^`: pitch up, `R_L(-δ)`.
    PitchUp,
    /// `\`: roll left, `R_H(δ)`.
    RollLeft,
    /// `/`: roll right, `R_H(-δ)`.
    RollRight,
    /// `|`: turn around, `R_U(180°)`.
    TurnAround,
    /// `$`: roll so that L is horizontal.
    RollHorizontal,
    /// `[`: push the state.
    Push,
    /// `]`: pop the state.
    Pop,
    /// `{`: start a polygon.
    PolygonStart,
    /// `}`: close a polygon.
    PolygonEnd,
    /// `.`: record a polygon vertex.
    Vertex,
    /// `!`: thinner (or set the width).
    Thinner,
    /// `'`: next colour (or set the colour index).
    Colour,
    /// A symbol with an instanced mesh: the index of its [`InstanceSpec`](crate::InstanceSpec).
    Instance(u32),
}

/// The built-in commands, with the Unicode forms ABOP prints (`−` U+2212 for `-`, `∧`
/// U+2227 for `^`).
const BUILTIN: [(char, Action); 17] = [
    ('+', Action::TurnLeft),
    ('-', Action::TurnRight),
    ('\u{2212}', Action::TurnRight),
    ('&', Action::PitchDown),
    ('^', Action::PitchUp),
    ('\u{2227}', Action::PitchUp),
    ('\\', Action::RollLeft),
    ('/', Action::RollRight),
    ('|', Action::TurnAround),
    ('$', Action::RollHorizontal),
    ('[', Action::Push),
    (']', Action::Pop),
    ('{', Action::PolygonStart),
    ('}', Action::PolygonEnd),
    ('.', Action::Vertex),
    ('!', Action::Thinner),
    ('\'', Action::Colour),
];

/// Symbol → action: a dense table for ASCII, a short list for everything else.
#[derive(Clone, Debug)]
pub(crate) struct SymbolTable {
    ascii: [Action; 128],
    other: Vec<(char, Action)>,
}

impl SymbolTable {
    /// The table for a turtle: built-in commands, then the move set, then the draw set, then
    /// the instanced symbols, each later one overriding an earlier one for the same symbol.
    pub(crate) fn new(draw: &[char], moves: &[char], instanced: &[char]) -> Self {
        let mut t = Self {
            ascii: [Action::Ignore; 128],
            other: Vec::new(),
        };
        for (c, a) in BUILTIN {
            t.set(c, a);
        }
        for &c in moves {
            t.set(c, Action::Move);
        }
        for &c in draw {
            t.set(c, Action::Draw);
        }
        for (i, &c) in instanced.iter().enumerate() {
            // The caller bounds the number of instanced symbols well below u32::MAX.
            t.set(c, Action::Instance(u32::try_from(i).unwrap_or(u32::MAX)));
        }
        t
    }

    fn set(&mut self, c: char, a: Action) {
        let u = c as u32;
        if u < 128 {
            self.ascii[u as usize] = a;
        } else if let Some(e) = self.other.iter_mut().find(|e| e.0 == c) {
            e.1 = a;
        } else {
            self.other.push((c, a));
        }
    }

    /// The action of `c`.
    #[inline(always)]
    pub(crate) fn get(&self, c: char) -> Action {
        let u = c as u32;
        if u < 128 {
            self.ascii[u as usize]
        } else {
            self.get_other(c)
        }
    }

    #[cold]
    fn get_other(&self, c: char) -> Action {
        self.other
            .iter()
            .find(|e| e.0 == c)
            .map_or(Action::Ignore, |e| e.1)
    }

    /// How many of `symbols` are drawn (the exact segment count of a word) and how many are
    /// instanced.
    pub(crate) fn count(&self, symbols: SymbolSlice<'_>) -> (usize, usize) {
        match symbols {
            SymbolSlice::Ascii(s) => self.count_in(s),
            SymbolSlice::Chars(s) => self.count_in(s),
        }
    }

    fn count_in<S: Copy + Into<char>>(&self, symbols: &[S]) -> (usize, usize) {
        let mut draws = 0usize;
        let mut instances = 0usize;
        for &c in symbols {
            match self.get(c.into()) {
                Action::Draw => draws += 1,
                Action::Instance(_) => instances += 1,
                _ => {}
            }
        }
        (draws, instances)
    }
}

/// `(sin, cos)` of an angle in degrees, exact at every multiple of 90° (so that `F+F+F+F`
/// with δ = 90° closes exactly): the angle is reduced to a quadrant and a remainder in
/// [-45°, 45°] before the trigonometry.
pub(crate) fn sin_cos_degrees(degrees: f64) -> (f64, f64) {
    let r = degrees % 360.0;
    let q = (r / 90.0).round();
    let (s, c) = (r - q * 90.0).to_radians().sin_cos();
    match (q as i64).rem_euclid(4) {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quarter_turns_are_exact() {
        assert_eq!(sin_cos_degrees(0.0), (0.0, 1.0));
        assert_eq!(sin_cos_degrees(90.0), (1.0, 0.0));
        assert_eq!(sin_cos_degrees(-90.0), (-1.0, 0.0));
        let (s, c) = sin_cos_degrees(180.0);
        assert_eq!((s.abs(), c), (0.0, -1.0));
        assert_eq!(sin_cos_degrees(270.0), (-1.0, 0.0));
        assert_eq!(sin_cos_degrees(450.0), (1.0, 0.0));
    }

    #[test]
    fn other_angles_match_the_library() {
        for k in -1000..1000 {
            let d = f64::from(k) * 0.731;
            let (s, c) = sin_cos_degrees(d);
            let (s0, c0) = d.to_radians().sin_cos();
            assert!((s - s0).abs() < 1e-13 && (c - c0).abs() < 1e-13, "{d}");
        }
    }

    #[test]
    fn later_sets_override_earlier_ones() {
        let t = SymbolTable::new(&['F', '+'], &['f', 'F'], &['A']);
        assert_eq!(t.get('F'), Action::Draw);
        assert_eq!(t.get('+'), Action::Draw);
        assert_eq!(t.get('f'), Action::Move);
        assert_eq!(t.get('A'), Action::Instance(0));
        assert_eq!(t.get('\u{2212}'), Action::TurnRight);
        assert_eq!(t.get('é'), Action::Ignore);
        assert_eq!(t.count(SymbolSlice::Ascii(b"FAx+")), (2, 1));
        assert_eq!(
            t.count(SymbolSlice::Chars(&['F', 'A', 'x', '+', '\u{2212}'])),
            (2, 1)
        );
    }
}

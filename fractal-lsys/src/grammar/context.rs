//! Context matching in bracketed words, as ABOP §1.8 (p. 32) and the cpfg simulator define
//! it.
//!
//! * The left context is searched leftwards from the module. A `]` starts a branch that is
//!   not on the path to the root: the search jumps to the matching `[` and goes on before
//!   it. A `[` is the start of the branch the module is in: the search moves out of it, to
//!   the parent. So in `ABC[DE][SG[HI[JK]L]MNO]` the left context of `S` is `…BC`.
//! * The right context is searched rightwards. A `[` that the pattern does not ask for starts
//!   a lateral branch, skipped whole; a `]` ends the module's branch, so the search fails.
//!   A `[` in the pattern descends into the branch found there, and a `]` in the pattern
//!   skips the rest of that branch. So `S > G[H]M` holds in the word above.
//! * Symbols of the ignore list (`#ignore`) are skipped in both directions (brackets are
//!   never ignored).
//!
//! A module matches a pattern module when the symbols are equal and it has as many
//! parameters as the pattern has formal parameters; those are bound to the parameters.

use super::rules::Pat;
use crate::word::{SymbolSlice, Word};

/// For every `[` the index of its `]` and vice versa (`u32::MAX` for other symbols and
/// unmatched brackets).
#[derive(Clone, Debug, Default)]
pub(super) struct Brackets {
    partner: Vec<u32>,
}

const NONE: u32 = u32::MAX;

impl Brackets {
    /// Matches the brackets of `symbols` in one pass.
    pub(super) fn new(symbols: SymbolSlice<'_>) -> Self {
        match symbols {
            SymbolSlice::Ascii(s) => Self::of(s),
            SymbolSlice::Chars(s) => Self::of(s),
        }
    }

    fn of<S: Copy + Into<char>>(symbols: &[S]) -> Self {
        let mut partner = vec![NONE; symbols.len()];
        let mut open: Vec<usize> = Vec::new();
        for (i, &c) in symbols.iter().enumerate() {
            match c.into() {
                '[' => open.push(i),
                ']' => {
                    if let Some(j) = open.pop() {
                        partner[i] = u32::try_from(j).unwrap_or(NONE);
                        partner[j] = u32::try_from(i).unwrap_or(NONE);
                    }
                }
                _ => {}
            }
        }
        Self { partner }
    }

    fn partner(&self, i: usize) -> Option<usize> {
        match self.partner.get(i) {
            Some(&p) if p != NONE => Some(p as usize),
            _ => None,
        }
    }
}

/// The ignore list as a lookup table.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct Ignore {
    ascii: [bool; 128],
    /// The non-ASCII symbols, sorted.
    other: Vec<char>,
}

impl Ignore {
    /// The lookup table for `symbols` (brackets in it are not ignored).
    pub(super) fn new(symbols: &[char]) -> Self {
        let mut ascii = [false; 128];
        let mut other = Vec::new();
        for &c in symbols {
            if matches!(c, '[' | ']') {
                continue;
            }
            let code = u32::from(c);
            if code < 128 {
                ascii[code as usize] = true;
            } else {
                other.push(c);
            }
        }
        other.sort_unstable();
        other.dedup();
        Self { ascii, other }
    }

    /// Whether `c` is skipped in context matching.
    pub(super) fn contains(&self, c: char) -> bool {
        let code = u32::from(c);
        if code < 128 {
            self.ascii[code as usize]
        } else {
            self.other.binary_search(&c).is_ok()
        }
    }
}

/// Compares module `j` of `word` (whose symbols are `symbols`) with a pattern module and
/// binds its parameters.
fn bind<S: Copy + Into<char>>(
    word: &Word,
    symbols: &[S],
    j: usize,
    (symbol, arity, slot): (char, u8, u16),
    vars: &mut [f64],
) -> bool {
    if symbols.get(j).map(|&c| c.into()) != Some(symbol) {
        return false;
    }
    let params = word.params(j);
    if params.len() != usize::from(arity) {
        return false;
    }
    let start = usize::from(slot);
    match vars.get_mut(start..start + params.len()) {
        Some(dst) => {
            dst.copy_from_slice(params);
            true
        }
        None => false,
    }
}

/// The context of a module in an eagerly rewritten word.
#[derive(Clone, Copy, Debug)]
pub(super) struct Context<'w> {
    pub(super) word: &'w Word,
    pub(super) index: usize,
    pub(super) brackets: &'w Brackets,
}

impl Context<'_> {
    /// Whether the left context `left` and the right context `right` of a production hold
    /// around the module (an empty pattern always holds), binding their formal parameters
    /// in `vars`: the left context first, the right one only when the left one holds.
    pub(super) fn matches(
        self,
        left: &[Pat],
        right: &[Pat],
        ignore: &Ignore,
        vars: &mut [f64],
    ) -> bool {
        (left.is_empty() || self.matches_left(left, ignore, vars))
            && (right.is_empty() || self.matches_right(right, ignore, vars))
    }

    fn matches_left(self, pattern: &[Pat], ignore: &Ignore, vars: &mut [f64]) -> bool {
        match self.word.symbols() {
            SymbolSlice::Ascii(s) => matches_left(self, s, pattern, ignore, vars),
            SymbolSlice::Chars(s) => matches_left(self, s, pattern, ignore, vars),
        }
    }

    fn matches_right(self, pattern: &[Pat], ignore: &Ignore, vars: &mut [f64]) -> bool {
        match self.word.symbols() {
            SymbolSlice::Ascii(s) => matches_right(self, s, pattern, ignore, vars),
            SymbolSlice::Chars(s) => matches_right(self, s, pattern, ignore, vars),
        }
    }
}

/// Whether the left context `pattern` (modules only) holds before the module of `ctx`,
/// whose word's symbols are `symbols`.
fn matches_left<S: Copy + Into<char>>(
    ctx: Context<'_>,
    symbols: &[S],
    pattern: &[Pat],
    ignore: &Ignore,
    vars: &mut [f64],
) -> bool {
    let Context { word, brackets, .. } = ctx;
    let mut j = ctx.index;
    for pat in pattern.iter().rev() {
        let Pat::Module {
            symbol,
            arity,
            slot,
        } = *pat
        else {
            return false;
        };
        loop {
            if j == 0 {
                return false;
            }
            j -= 1;
            let Some(c) = symbols.get(j).map(|&c| c.into()) else {
                return false;
            };
            if c == ']' {
                match brackets.partner(j) {
                    Some(open) => j = open,
                    None => return false,
                }
                continue;
            }
            if c == '[' || ignore.contains(c) {
                continue;
            }
            if !bind(word, symbols, j, (symbol, arity, slot), vars) {
                return false;
            }
            break;
        }
    }
    true
}

/// Whether the right context `pattern` holds after the module of `ctx`, whose word's
/// symbols are `symbols`.
fn matches_right<S: Copy + Into<char>>(
    ctx: Context<'_>,
    symbols: &[S],
    pattern: &[Pat],
    ignore: &Ignore,
    vars: &mut [f64],
) -> bool {
    let Context { word, brackets, .. } = ctx;
    let at = |j: usize| symbols.get(j).map(|&c| c.into());
    let mut j = ctx.index + 1;
    for pat in pattern {
        match *pat {
            Pat::Open => {
                while at(j).is_some_and(|c| c != '[' && ignore.contains(c)) {
                    j += 1;
                }
                if at(j) != Some('[') {
                    return false;
                }
                j += 1;
            }
            Pat::Close => {
                // Skip the rest of the branch entered by the pattern's `[`.
                loop {
                    match at(j) {
                        None => return false,
                        Some('[') => match brackets.partner(j) {
                            Some(close) => j = close + 1,
                            None => return false,
                        },
                        Some(']') => {
                            j += 1;
                            break;
                        }
                        Some(_) => j += 1,
                    }
                }
            }
            Pat::Module {
                symbol,
                arity,
                slot,
            } => {
                loop {
                    match at(j) {
                        None | Some(']') => return false,
                        Some('[') => match brackets.partner(j) {
                            Some(close) => j = close + 1,
                            None => return false,
                        },
                        Some(c) if ignore.contains(c) => j += 1,
                        Some(_) => break,
                    }
                }
                if !bind(word, symbols, j, (symbol, arity, slot), vars) {
                    return false;
                }
                j += 1;
            }
        }
    }
    true
}

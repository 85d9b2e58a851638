//! The fast path for D0L systems (deterministic, context-free, non-parametric; brackets
//! allowed): a dense successor table for ASCII symbols with a map for the others, exact
//! word lengths known (and checked against the limits) before anything is allocated, and a
//! fill made of fixed-width block copies.
//!
//! The length of every word of an n-step derivation comes from the symbol counts: with
//! `c_k[s]` the number of symbols `s` in word k, `c_{k+1}[t] = Σ_s c_k[s] · #t(succ(s))`
//! (ABOP §1.2's growth functions), a product over the alphabet that costs nothing next to
//! the rewriting. So one buffer is sized for the last word and the one before it, and the
//! words are rewritten back and forth between its two halves.
//!
//! When the axiom and every successor are ASCII (nearly every grammar), so is every word of
//! the derivation: the table and the words hold bytes, a quarter of the memory of `char`s,
//! which matters because writing fresh memory (first-touch page faults) is most of the cost
//! of deriving a long word. Otherwise they hold `char`s. The kernel is generic over the two.

use std::collections::HashMap;

use super::Limits;
use super::rules::Rules;
use crate::error::Error;
use crate::word::{SymbolSlice, SymbolVec};

/// A symbol type of the kernel: `u8` for ASCII alphabets, `char` for the others.
trait Sym: Copy + Default + Into<char> {
    /// Symbols copied per block. Every successor is copied in blocks of this many symbols
    /// (16 bytes or 32), so the table and the output carry this much padding and the copies
    /// have a fixed width the compiler turns into one or two vector moves.
    const BLOCK: usize;

    /// The index of the symbol in the ASCII table, if it is ASCII.
    fn ascii(self) -> Option<usize>;
}

impl Sym for u8 {
    const BLOCK: usize = 16;

    #[inline(always)]
    fn ascii(self) -> Option<usize> {
        // Byte storage only ever holds ASCII (below 128), so the mask changes nothing; it
        // lets the compiler drop the bounds check on the 128-entry table.
        Some(usize::from(self & 0x7f))
    }
}

impl Sym for char {
    const BLOCK: usize = 8;

    #[inline(always)]
    fn ascii(self) -> Option<usize> {
        let code = u32::from(self);
        (code < 128).then_some(code as usize)
    }
}

/// Output symbols that can hold an input symbol `I`: bytes hold bytes, `char`s hold both.
trait Widen<I>: Sym {
    fn widen(i: I) -> Self;
}

impl Widen<Self> for u8 {
    #[inline(always)]
    fn widen(i: Self) -> Self {
        i
    }
}

impl Widen<u8> for char {
    #[inline(always)]
    fn widen(i: u8) -> Self {
        Self::from(i)
    }
}

impl Widen<Self> for char {
    #[inline(always)]
    fn widen(i: Self) -> Self {
        i
    }
}

/// Where a symbol's successor lies in the table's flat symbols.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub(super) struct Entry {
    pub(super) start: u32,
    pub(super) len: u32,
    /// Whether the symbol has a production (otherwise the entry is the symbol itself).
    pub(super) rule: bool,
}

/// The 128 ASCII symbols, then every successor, then the axiom, then a block of padding:
/// bytes when they are all ASCII.
#[derive(Clone, Debug, PartialEq)]
enum Flat {
    Ascii(Vec<u8>),
    Chars(Vec<char>),
}

/// The successor table of a D0L system.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct D0lTable {
    /// Entries of the ASCII symbols; symbols without productions point at themselves.
    ascii: [Entry; 128],
    /// Entries of the non-ASCII symbols that have productions.
    other: HashMap<char, Entry>,
    /// The symbols the entries point into.
    flat: Flat,
    /// The axiom's place in `flat`.
    pub(super) axiom: Entry,
    /// Index in `alphabet` of each ASCII symbol that occurs (`u32::MAX` otherwise).
    ascii_index: [u32; 128],
    /// Index of each other symbol that occurs.
    other_index: HashMap<char, u32>,
    /// The number of symbols indexed.
    alphabet: usize,
    /// For each symbol of the alphabet: `None` when it has no production, else its
    /// successor as (symbol index, count) pairs.
    growth: Vec<Option<Vec<(u32, u64)>>>,
    /// The symbol counts of the axiom.
    axiom_counts: Vec<u64>,
}

fn to_u32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

/// How one derivation uses its buffer: the lengths of words 0 to n, where the halves
/// split, and the size of the whole.
struct Plan {
    lengths: Vec<u64>,
    half: usize,
    size: usize,
}

impl D0lTable {
    /// The table of a system whose productions are all deterministic, context-free and
    /// non-parametric.
    pub(super) fn new(rules: &Rules, axiom: SymbolSlice<'_>) -> Self {
        let mut flat: Vec<char> = (0u8..128).map(char::from).collect();
        let mut ascii = [Entry::default(); 128];
        for (k, e) in ascii.iter_mut().enumerate() {
            *e = Entry {
                start: to_u32(k),
                len: 1,
                rule: false,
            };
        }
        let mut other = HashMap::new();
        for p in &rules.productions {
            let entry = Entry {
                start: to_u32(flat.len()),
                len: to_u32(p.successor.len()),
                rule: true,
            };
            flat.extend(p.successor.iter().map(|m| m.symbol));
            let code = u32::from(p.pred);
            if code < 128 {
                ascii[code as usize] = entry;
            } else {
                other.insert(p.pred, entry);
            }
        }
        let axiom_entry = Entry {
            start: to_u32(flat.len()),
            len: to_u32(axiom.len()),
            rule: false,
        };
        flat.extend(axiom.iter());
        // Every symbol that can occur in a word is in `flat`: the words are ASCII when it is.
        let flat = if flat.iter().all(char::is_ascii) {
            let mut bytes: Vec<u8> = flat.iter().map(|&c| c as u8).collect();
            bytes.resize(bytes.len() + u8::BLOCK, 0);
            Flat::Ascii(bytes)
        } else {
            flat.resize(flat.len() + char::BLOCK, '\0');
            Flat::Chars(flat)
        };
        let mut table = Self {
            ascii,
            other,
            flat,
            axiom: axiom_entry,
            ascii_index: [u32::MAX; 128],
            other_index: HashMap::new(),
            alphabet: 0,
            growth: Vec::new(),
            axiom_counts: Vec::new(),
        };
        // Number every symbol that can occur: the axiom's and the successors'.
        let mut symbols: Vec<char> = axiom.iter().collect();
        for p in &rules.productions {
            symbols.push(p.pred);
            symbols.extend(p.successor.iter().map(|m| m.symbol));
        }
        for &c in &symbols {
            table.index_or_insert(c);
        }
        table.growth = vec![None; table.alphabet];
        for p in &rules.productions {
            let mut targets: Vec<u32> = p
                .successor
                .iter()
                .map(|m| table.index_or_insert(m.symbol))
                .collect();
            targets.sort_unstable();
            let mut counts: Vec<(u32, u64)> = Vec::new();
            for t in targets {
                match counts.last_mut() {
                    Some((u, n)) if *u == t => *n += 1,
                    _ => counts.push((t, 1)),
                }
            }
            let s = table.index_or_insert(p.pred) as usize;
            if let Some(slot) = table.growth.get_mut(s) {
                *slot = Some(counts);
            }
        }
        let mut axiom_counts = vec![0u64; table.alphabet];
        for c in axiom {
            if let Some(n) = axiom_counts.get_mut(table.index_or_insert(c) as usize) {
                *n += 1;
            }
        }
        table.axiom_counts = axiom_counts;
        table
    }

    /// The index of `c` in the alphabet, numbering it if it is new.
    fn index_or_insert(&mut self, c: char) -> u32 {
        let next = to_u32(self.alphabet);
        let code = u32::from(c);
        let k = if code < 128 {
            let slot = &mut self.ascii_index[code as usize];
            if *slot == u32::MAX {
                *slot = next;
            }
            *slot
        } else {
            *self.other_index.entry(c).or_insert(next)
        };
        if k == next {
            self.alphabet += 1;
        }
        k
    }

    /// The bytes of one symbol of the words and the symbols of padding a buffer needs.
    fn layout(&self) -> Layout {
        match self.flat {
            Flat::Ascii(_) => Layout::of::<u8>(),
            Flat::Chars(_) => Layout::of::<char>(),
        }
    }

    /// The lengths of words 0 to `n`, from the symbol counts.
    ///
    /// # Errors
    ///
    /// [`Error::LimitExceeded`] as soon as a word would have more than
    /// `limits.max_modules` modules (or, alone, more than `limits.max_bytes` bytes).
    fn lengths(&self, n: u32, limits: &Limits) -> Result<Vec<u64>, Error> {
        let layout = self.layout();
        let mut counts = self.axiom_counts.clone();
        let mut next = vec![0u64; counts.len()];
        let mut lengths = Vec::with_capacity(n as usize + 1);
        let axiom_len = counts.iter().fold(0u64, |a, &b| a.saturating_add(b));
        check(axiom_len, 0, layout, limits)?;
        lengths.push(axiom_len);
        for _ in 0..n {
            next.iter_mut().for_each(|x| *x = 0);
            for (s, &count) in counts.iter().enumerate() {
                if count == 0 {
                    continue;
                }
                match self.growth.get(s) {
                    Some(Some(successor)) => {
                        for &(t, k) in successor {
                            if let Some(x) = next.get_mut(t as usize) {
                                *x = x.saturating_add(count.saturating_mul(k));
                            }
                        }
                    }
                    _ => {
                        if let Some(x) = next.get_mut(s) {
                            *x = x.saturating_add(count);
                        }
                    }
                }
            }
            core::mem::swap(&mut counts, &mut next);
            let len = counts.iter().fold(0u64, |a, &b| a.saturating_add(b));
            check(len, 0, layout, limits)?;
            lengths.push(len);
        }
        Ok(lengths)
    }

    /// The lengths of an `n`-step derivation and the layout of its buffer, checked against
    /// `limits`.
    fn plan(&self, n: u32, limits: &Limits) -> Result<Plan, Error> {
        let layout = self.layout();
        let lengths = self.lengths(n, limits)?;
        let n = n as usize;
        // Words with the parity of `n` live at the start of the buffer (so word `n` ends up
        // there), the others after them.
        let mut max_same = 0u64;
        let mut max_other = 0u64;
        for (k, &len) in lengths.iter().enumerate() {
            if (n - k).is_multiple_of(2) {
                max_same = max_same.max(len);
            } else {
                max_other = max_other.max(len);
            }
        }
        let second = if n == 0 { 0 } else { max_other + layout.block };
        check(max_same, second, layout, limits)?;
        // `check` bounds both by `max_modules` and `max_bytes`, so they fit a usize.
        let half = usize::try_from(max_same.saturating_add(layout.block)).unwrap_or(usize::MAX);
        let size = half.saturating_add(usize::try_from(second).unwrap_or(usize::MAX));
        Ok(Plan {
            lengths,
            half,
            size,
        })
    }

    /// Derives word `n` into `buf` (whose memory is reused when it holds symbols of the
    /// table's kind; its contents are overwritten).
    ///
    /// The lengths of all words are computed first and checked against `limits`; then
    /// `buf` is sized once to hold the largest words of each parity side by side, and each
    /// step rewrites one half into the other. At the end `buf` holds word `n` (its capacity
    /// is kept, so deriving again into it allocates nothing).
    ///
    /// # Errors
    ///
    /// [`Error::LimitExceeded`] when a word would have more than `limits.max_modules`
    /// modules or the buffer would take more than `limits.max_bytes` bytes; `buf` is left
    /// as it was then.
    pub(super) fn derive_into(
        &self,
        n: u32,
        buf: &mut SymbolVec,
        limits: &Limits,
    ) -> Result<(), Error> {
        let plan = self.plan(n, limits)?;
        match &self.flat {
            Flat::Ascii(flat) => {
                if !matches!(buf, SymbolVec::Ascii(_)) {
                    *buf = SymbolVec::Ascii(Vec::new());
                }
                if let SymbolVec::Ascii(v) = buf {
                    self.run(flat, self.axiom, &plan, v);
                }
            }
            Flat::Chars(flat) => {
                if !matches!(buf, SymbolVec::Chars(_)) {
                    *buf = SymbolVec::Chars(Vec::new());
                }
                if let SymbolVec::Chars(v) = buf {
                    self.run(flat, self.axiom, &plan, v);
                }
            }
        }
        Ok(())
    }

    /// Runs the derivation of `plan` from the axiom at `axiom` in `flat`, in `buf`.
    fn run<S: Widen<S>>(&self, flat: &[S], axiom: Entry, plan: &Plan, buf: &mut Vec<S>) {
        if buf.capacity() < plan.size {
            // The old contents are overwritten anyway: rather than growing (copying them)
            // and filling with zeros, take fresh zeroed memory, which for a large buffer
            // comes from the operating system already zeroed, so nothing is written twice.
            *buf = vec![S::default(); plan.size];
        } else if buf.len() < plan.size {
            buf.resize(plan.size, S::default());
        }
        let n = plan.lengths.len() - 1;
        let (same, other) = buf.split_at_mut(plan.half);
        let first: &mut [S] = if n.is_multiple_of(2) { same } else { other };
        let axiom = symbols_of(flat, axiom);
        if let Some(dst) = first.get_mut(..axiom.len()) {
            dst.copy_from_slice(axiom);
        }
        for (k, &len) in plan.lengths.iter().enumerate().take(n) {
            let len = usize::try_from(len).unwrap_or(usize::MAX);
            let (same, other) = buf.split_at_mut(plan.half);
            let (src, dst) = if (n - k).is_multiple_of(2) {
                (&*same, other)
            } else {
                (&*other, same)
            };
            self.fill(flat, src.get(..len).unwrap_or(&[]), dst);
        }
        let last = plan.lengths.last().copied().unwrap_or(0);
        buf.truncate(usize::try_from(last).unwrap_or(usize::MAX));
    }

    /// The entry of `c`: its successor, or `None` for a non-ASCII symbol without a
    /// production.
    #[inline]
    pub(super) fn entry(&self, c: char) -> Option<Entry> {
        let code = u32::from(c);
        if code < 128 {
            Some(self.ascii[code as usize])
        } else {
            self.other.get(&c).copied()
        }
    }

    /// Symbol `i` of the flat table (`'\0'` past its end).
    #[inline]
    pub(super) fn flat_symbol(&self, i: usize) -> char {
        match &self.flat {
            Flat::Ascii(f) => f.get(i).map_or('\0', |&b| char::from(b)),
            Flat::Chars(f) => f.get(i).copied().unwrap_or('\0'),
        }
    }

    /// The length of the word that rewriting `word` gives.
    fn next_len<I: Sym>(&self, word: &[I]) -> u64 {
        let mut total = 0u64;
        for &c in word {
            total += match c.ascii() {
                Some(k) => u64::from(self.ascii[k].len),
                None => self.other.get(&c.into()).map_or(1, |e| u64::from(e.len)),
            };
        }
        total
    }

    /// Rewrites `word` once. The next length is computed first and checked against
    /// `limits`; then the word is allocated once and filled.
    ///
    /// # Errors
    ///
    /// [`Error::LimitExceeded`] when the next word would have more than
    /// `limits.max_modules` modules or take more than `limits.max_bytes` bytes; nothing has
    /// been allocated for it then.
    pub(super) fn rewrite(
        &self,
        word: SymbolSlice<'_>,
        limits: &Limits,
    ) -> Result<SymbolVec, Error> {
        Ok(match (&self.flat, word) {
            (Flat::Ascii(flat), SymbolSlice::Ascii(w)) => {
                SymbolVec::Ascii(self.rewrite_with(flat, w, limits)?)
            }
            (Flat::Chars(flat), SymbolSlice::Ascii(w)) => {
                SymbolVec::Chars(self.rewrite_with(flat, w, limits)?)
            }
            (Flat::Chars(flat), SymbolSlice::Chars(w)) => {
                SymbolVec::Chars(self.rewrite_with(flat, w, limits)?)
            }
            (Flat::Ascii(flat), SymbolSlice::Chars(w)) => {
                // A word stored as `char`s for an ASCII system: not one of its own words,
                // which are all ASCII. Its symbols without productions stay as they are, so
                // the result is `char`s too.
                let wide: Vec<char> = flat.iter().map(|&b| char::from(b)).collect();
                SymbolVec::Chars(self.rewrite_with(&wide, w, limits)?)
            }
        })
    }

    fn rewrite_with<I: Sym, O: Widen<I>>(
        &self,
        flat: &[O],
        word: &[I],
        limits: &Limits,
    ) -> Result<Vec<O>, Error> {
        let total = self.next_len(word);
        check(total, 0, Layout::of::<O>(), limits)?;
        // `check` bounds `total` by `max_modules: usize`.
        let total = usize::try_from(total).unwrap_or(usize::MAX);
        let mut out = vec![O::default(); total.saturating_add(O::BLOCK)];
        let written = self.fill(flat, word, &mut out);
        out.truncate(total.min(written));
        Ok(out)
    }

    /// Writes the rewriting of `word` to the start of `out`, which must have room for it
    /// and `O::BLOCK` symbols more (the block copies overhang); returns its length. `flat`
    /// is the table's flat symbols (with its padding).
    #[inline]
    fn fill<I: Sym, O: Widen<I>>(&self, flat: &[O], word: &[I], out: &mut [O]) -> usize {
        let mut pos = 0usize;
        for &c in word {
            if let Some(code) = c.ascii() {
                let e = self.ascii[code];
                let (start, len) = (e.start as usize, e.len as usize);
                // Copy whole blocks, at least one (most successors fit one): the padding of
                // `flat` and `out` takes the overhang, and the next successor overwrites it.
                let mut k = 0;
                loop {
                    if let (Some(dst), Some(src)) = (
                        out.get_mut(pos + k..pos + k + O::BLOCK),
                        flat.get(start + k..start + k + O::BLOCK),
                    ) {
                        dst.copy_from_slice(src);
                    }
                    k += O::BLOCK;
                    if k >= len {
                        break;
                    }
                }
                pos += len;
            } else if let Some(e) = self.other.get(&c.into()) {
                let src = symbols_of(flat, *e);
                if let Some(dst) = out.get_mut(pos..pos + src.len()) {
                    dst.copy_from_slice(src);
                }
                pos += src.len();
            } else {
                if let Some(slot) = out.get_mut(pos) {
                    *slot = O::widen(c);
                }
                pos += 1;
            }
        }
        pos
    }
}

/// The symbols of an entry of `flat`.
fn symbols_of<S>(flat: &[S], e: Entry) -> &[S] {
    let start = (e.start as usize).min(flat.len());
    let end = (start + e.len as usize).min(flat.len());
    &flat[start..end]
}

/// The memory of a word's symbols: bytes per symbol, symbols of padding.
#[derive(Clone, Copy, Debug)]
struct Layout {
    bytes: u64,
    block: u64,
}

impl Layout {
    fn of<S: Sym>() -> Self {
        Self {
            bytes: size_of::<S>() as u64,
            block: S::BLOCK as u64,
        }
    }
}

/// Checks a D0L word of `total` modules, in a buffer with `extra` more symbols (the copy
/// padding, the other half of a derivation buffer), against `limits`.
fn check(total: u64, extra: u64, layout: Layout, limits: &Limits) -> Result<(), Error> {
    let max_modules = u64::try_from(limits.max_modules).unwrap_or(u64::MAX);
    if total > max_modules {
        return Err(Error::LimitExceeded {
            what: "derived word (modules)",
            limit: max_modules,
            requested: total,
        });
    }
    let bytes = total
        .saturating_add(extra)
        .saturating_add(layout.block)
        .saturating_mul(layout.bytes);
    // Never more than a `Vec` can hold, whatever the limits say.
    let max_bytes = u64::try_from(limits.max_bytes)
        .unwrap_or(u64::MAX)
        .min(isize::MAX as u64);
    if bytes > max_bytes {
        return Err(Error::LimitExceeded {
            what: "derived word (bytes)",
            limit: max_bytes,
            requested: bytes,
        });
    }
    Ok(())
}

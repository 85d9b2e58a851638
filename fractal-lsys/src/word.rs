//! A word of an L-system: a sequence of modules, each a symbol with zero or more real
//! parameters (ABOP chapter 1.10's "modules").
//!
//! The symbols are stored apart from the parameters (structure of arrays), so a word of a
//! non-parametric system is one plain vector of symbols and rewriting it is a sequence of
//! slice copies. The symbols take one byte each when they are all ASCII (the symbols of
//! nearly every grammar) and a `char` (four bytes) each otherwise: [`SymbolSlice`] is the
//! view of either, which fast loops match once and then run over a plain slice.

use core::fmt;
use core::iter::FusedIterator;
use core::slice;

/// One module of a [`Word`]: a symbol and its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Module<'a> {
    /// The symbol (`F`, `+`, `A`, ...).
    pub symbol: char,
    /// Its actual parameters, empty for a non-parametric module.
    pub params: &'a [f64],
}

/// The symbols of a [`Word`] as the word stores them: one byte a symbol when they are all
/// ASCII, one `char` a symbol otherwise.
///
/// Loops that must be fast match on the two cases once and run over the slice; everything
/// else can use the `char` methods ([`SymbolSlice::get`], [`SymbolSlice::iter`]), which are
/// the same for both. Equality compares the symbols, not the storage: an ASCII word equals
/// the same symbols stored as `char`s.
///
/// ```
/// use fractal_lsys::{SymbolSlice, Word};
///
/// let word = Word::from_symbols("F+F");
/// match word.symbols() {
///     SymbolSlice::Ascii(bytes) => assert_eq!(bytes, b"F+F"),
///     SymbolSlice::Chars(_) => unreachable!("an ASCII word is stored as bytes"),
/// }
/// let unicode = Word::from_symbols("F−F");
/// assert!(matches!(unicode.symbols(), SymbolSlice::Chars(_)));
/// assert_eq!(unicode.symbols().get(1), Some('−'));
/// assert_eq!(unicode.symbols().iter().collect::<String>(), "F−F");
/// ```
#[derive(Clone, Copy, Debug)]
pub enum SymbolSlice<'a> {
    /// ASCII symbols, one byte each (a word stores only bytes below 128 here; a byte of
    /// 128 or more, in a slice made elsewhere, reads as the `char` of the same code).
    Ascii(&'a [u8]),
    /// Symbols of any kind, one `char` each.
    Chars(&'a [char]),
}

impl<'a> SymbolSlice<'a> {
    /// The number of symbols.
    #[inline]
    pub fn len(self) -> usize {
        match self {
            Self::Ascii(s) => s.len(),
            Self::Chars(s) => s.len(),
        }
    }

    /// Whether there are no symbols.
    #[inline]
    pub fn is_empty(self) -> bool {
        self.len() == 0
    }

    /// Symbol `i`, if there is one.
    #[inline]
    pub fn get(self, i: usize) -> Option<char> {
        match self {
            Self::Ascii(s) => s.get(i).map(|&b| char::from(b)),
            Self::Chars(s) => s.get(i).copied(),
        }
    }

    /// The symbols in order, as `char`s.
    #[inline]
    pub fn iter(self) -> SymbolIter<'a> {
        SymbolIter {
            inner: match self {
                Self::Ascii(s) => IterInner::Ascii(s.iter()),
                Self::Chars(s) => IterInner::Chars(s.iter()),
            },
        }
    }

    /// Whether `c` is one of the symbols.
    pub fn contains(self, c: char) -> bool {
        match self {
            Self::Ascii(s) => u8::try_from(c).is_ok_and(|b| s.contains(&b)),
            Self::Chars(s) => s.contains(&c),
        }
    }

    /// The bytes, when the symbols are stored as bytes.
    #[inline]
    pub fn as_ascii(self) -> Option<&'a [u8]> {
        match self {
            Self::Ascii(s) => Some(s),
            Self::Chars(_) => None,
        }
    }
}

impl PartialEq for SymbolSlice<'_> {
    fn eq(&self, other: &Self) -> bool {
        match (*self, *other) {
            (Self::Ascii(a), Self::Ascii(b)) => a == b,
            (Self::Chars(a), Self::Chars(b)) => a == b,
            (a, b) => a.len() == b.len() && a.iter().eq(b.iter()),
        }
    }
}

impl Eq for SymbolSlice<'_> {}

impl<'a> IntoIterator for SymbolSlice<'a> {
    type Item = char;
    type IntoIter = SymbolIter<'a>;

    fn into_iter(self) -> SymbolIter<'a> {
        self.iter()
    }
}

/// The symbols of a [`SymbolSlice`] (or a [`Word`]) as `char`s; made by
/// [`SymbolSlice::iter`] and [`Word::chars`].
#[derive(Clone, Debug)]
pub struct SymbolIter<'a> {
    inner: IterInner<'a>,
}

#[derive(Clone, Debug)]
enum IterInner<'a> {
    Ascii(slice::Iter<'a, u8>),
    Chars(slice::Iter<'a, char>),
}

impl Iterator for SymbolIter<'_> {
    type Item = char;

    #[inline]
    fn next(&mut self) -> Option<char> {
        match &mut self.inner {
            IterInner::Ascii(it) => it.next().map(|&b| char::from(b)),
            IterInner::Chars(it) => it.next().copied(),
        }
    }

    #[inline]
    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = self.len();
        (n, Some(n))
    }
}

impl DoubleEndedIterator for SymbolIter<'_> {
    #[inline]
    fn next_back(&mut self) -> Option<char> {
        match &mut self.inner {
            IterInner::Ascii(it) => it.next_back().map(|&b| char::from(b)),
            IterInner::Chars(it) => it.next_back().copied(),
        }
    }
}

impl ExactSizeIterator for SymbolIter<'_> {
    #[inline]
    fn len(&self) -> usize {
        match &self.inner {
            IterInner::Ascii(it) => it.len(),
            IterInner::Chars(it) => it.len(),
        }
    }
}

impl FusedIterator for SymbolIter<'_> {}

/// The owned symbols of a word: bytes while every symbol is ASCII, `char`s once one is not.
#[derive(Clone, Debug)]
pub(crate) enum SymbolVec {
    /// Only bytes below 128.
    Ascii(Vec<u8>),
    Chars(Vec<char>),
}

impl Default for SymbolVec {
    fn default() -> Self {
        Self::Ascii(Vec::new())
    }
}

impl SymbolVec {
    /// Empty storage for symbols that are all ASCII (`ascii`) or may not be.
    pub(crate) fn new(ascii: bool) -> Self {
        if ascii {
            Self::Ascii(Vec::new())
        } else {
            Self::Chars(Vec::new())
        }
    }

    /// The symbols of `chars`, as bytes when they are all ASCII.
    pub(crate) fn from_chars(chars: Vec<char>) -> Self {
        if chars.iter().all(char::is_ascii) {
            // Every char is below 128, so the cast is exact.
            Self::Ascii(chars.iter().map(|&c| c as u8).collect())
        } else {
            Self::Chars(chars)
        }
    }

    #[inline]
    pub(crate) fn view(&self) -> SymbolSlice<'_> {
        match self {
            Self::Ascii(v) => SymbolSlice::Ascii(v),
            Self::Chars(v) => SymbolSlice::Chars(v),
        }
    }

    #[inline]
    pub(crate) fn len(&self) -> usize {
        match self {
            Self::Ascii(v) => v.len(),
            Self::Chars(v) => v.len(),
        }
    }

    /// The capacity, in symbols.
    #[inline]
    pub(crate) fn capacity(&self) -> usize {
        match self {
            Self::Ascii(v) => v.capacity(),
            Self::Chars(v) => v.capacity(),
        }
    }

    /// The bytes one symbol takes.
    #[inline]
    pub(crate) fn symbol_bytes(&self) -> usize {
        match self {
            Self::Ascii(_) => 1,
            Self::Chars(_) => size_of::<char>(),
        }
    }

    /// Appends `c`, widening the storage to `char`s first if `c` is the first symbol that
    /// is not ASCII.
    #[inline(always)]
    pub(crate) fn push(&mut self, c: char) {
        match self {
            // An ASCII char is below 128, so the cast is exact.
            Self::Ascii(v) if c.is_ascii() => v.push(c as u8),
            Self::Chars(v) => v.push(c),
            Self::Ascii(_) => self.widen_and_push(c),
        }
    }

    /// [`SymbolVec::push`] of the first symbol that is not ASCII: the bytes become `char`s.
    #[cold]
    #[inline(never)]
    fn widen_and_push(&mut self, c: char) {
        if let Self::Ascii(v) = self {
            let mut wide = Vec::with_capacity(v.capacity().max(v.len() + 1));
            wide.extend(v.iter().map(|&b| char::from(b)));
            *self = Self::Chars(wide);
        }
        if let Self::Chars(v) = self {
            v.push(c);
        }
    }

    #[inline]
    pub(crate) fn clear(&mut self) {
        match self {
            Self::Ascii(v) => v.clear(),
            Self::Chars(v) => v.clear(),
        }
    }

    #[inline]
    pub(crate) fn reserve(&mut self, additional: usize) {
        match self {
            Self::Ascii(v) => v.reserve(additional),
            Self::Chars(v) => v.reserve(additional),
        }
    }

    #[inline]
    pub(crate) fn reserve_exact(&mut self, additional: usize) {
        match self {
            Self::Ascii(v) => v.reserve_exact(additional),
            Self::Chars(v) => v.reserve_exact(additional),
        }
    }

    pub(crate) fn shrink_to_fit(&mut self) {
        match self {
            Self::Ascii(v) => v.shrink_to_fit(),
            Self::Chars(v) => v.shrink_to_fit(),
        }
    }

    /// The symbols as `char`s.
    fn into_chars(self) -> Vec<char> {
        match self {
            Self::Ascii(v) => v.into_iter().map(char::from).collect(),
            Self::Chars(v) => v,
        }
    }
}

/// A derived string of modules: symbols with optional real parameters.
///
/// The symbols are kept apart from the parameters: one byte a symbol when every symbol is
/// ASCII, four (a `char`) otherwise (see [`Word::symbols`]). `ends[i]` is the end of module
/// `i`'s parameters in `params` (its start is `ends[i - 1]`, or 0). A word with no
/// parameters at all keeps `ends` empty, so a non-parametric ASCII word costs one byte a
/// module.
///
/// Two words are equal when their modules are, however their symbols are stored.
#[derive(Clone, Default)]
pub struct Word {
    symbols: SymbolVec,
    ends: Vec<u32>,
    params: Vec<f64>,
}

impl Word {
    /// An empty word.
    pub fn new() -> Self {
        Self::default()
    }

    /// A word of parameterless modules, one per `char` of `s` (whitespace included: strip
    /// it first if it is not meant as symbols).
    ///
    /// ```
    /// let w = fractal_lsys::Word::from_symbols("F+F");
    /// assert_eq!(w.len(), 3);
    /// assert_eq!(w.to_string(), "F+F");
    /// ```
    pub fn from_symbols(s: &str) -> Self {
        let symbols = if s.is_ascii() {
            SymbolVec::Ascii(s.as_bytes().to_vec())
        } else {
            SymbolVec::Chars(s.chars().collect())
        };
        Self {
            symbols,
            ends: Vec::new(),
            params: Vec::new(),
        }
    }

    /// Builds a word from its parts: symbols, parameter ends (empty, or one per symbol,
    /// non-decreasing, the last equal to `params.len()`), and the parameters. The symbols
    /// are stored as bytes when they are all ASCII.
    ///
    /// Returns `None` when the parts do not fit together.
    pub fn from_parts(symbols: Vec<char>, ends: Vec<u32>, params: Vec<f64>) -> Option<Self> {
        Self::from_storage(SymbolVec::from_chars(symbols), ends, params)
    }

    /// [`Word::from_parts`] with the symbols in their storage.
    pub(crate) fn from_storage(
        symbols: SymbolVec,
        ends: Vec<u32>,
        params: Vec<f64>,
    ) -> Option<Self> {
        let fits = if ends.is_empty() {
            params.is_empty()
        } else {
            ends.len() == symbols.len()
                && ends.windows(2).all(|w| w[0] <= w[1])
                && ends.last().map(|&e| e as usize) == Some(params.len())
        };
        fits.then_some(Self {
            symbols,
            ends,
            params,
        })
    }

    /// A word of parameterless modules with these symbols.
    pub(crate) fn from_symbol_vec(symbols: SymbolVec) -> Self {
        Self {
            symbols,
            ends: Vec::new(),
            params: Vec::new(),
        }
    }

    /// The number of modules.
    #[inline]
    pub fn len(&self) -> usize {
        self.symbols.len()
    }

    /// Whether the word has no modules.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether any module carries parameters storage (a parametric word).
    #[inline]
    pub fn is_parametric(&self) -> bool {
        !self.ends.is_empty()
    }

    /// The symbols, one per module, as the word stores them (bytes when they are all
    /// ASCII). Match on the [`SymbolSlice`] for a fast loop, or read it as `char`s.
    ///
    /// ```
    /// use fractal_lsys::LSystem;
    ///
    /// let koch = LSystem::parse("axiom: F-F-F-F\nF -> F-F+F+FF-F-F+F")?;
    /// let word = koch.derive(2)?;
    /// // Each F becomes 8 F's: 4 · 8² of them.
    /// assert_eq!(word.symbols().iter().filter(|&c| c == 'F').count(), 256);
    /// // An ASCII grammar derives ASCII words, one byte a symbol.
    /// let bytes = word.as_ascii().expect("ASCII");
    /// assert_eq!(bytes.iter().filter(|&&b| b == b'F').count(), 256);
    /// # Ok::<(), fractal_lsys::Error>(())
    /// ```
    #[inline]
    pub fn symbols(&self) -> SymbolSlice<'_> {
        self.symbols.view()
    }

    /// Symbol `i`, if there is one.
    #[inline]
    pub fn symbol(&self, i: usize) -> Option<char> {
        self.symbols().get(i)
    }

    /// The symbols in order, as `char`s.
    #[inline]
    pub fn chars(&self) -> SymbolIter<'_> {
        self.symbols().iter()
    }

    /// The symbols as bytes, when the word stores them so: a word whose symbols are all
    /// ASCII, built by [`Word::from_symbols`], [`Word::from_parts`] or [`Word::push`] or
    /// derived by a grammar whose axiom and successors are all ASCII. `None` for a word
    /// stored as `char`s.
    #[inline]
    pub fn as_ascii(&self) -> Option<&[u8]> {
        self.symbols().as_ascii()
    }

    /// All parameters, module after module.
    pub fn all_params(&self) -> &[f64] {
        &self.params
    }

    /// The parameters of module `i` (empty when it has none or `i` is out of range).
    #[inline]
    pub fn params(&self, i: usize) -> &[f64] {
        if self.ends.is_empty() || i >= self.ends.len() {
            return &[];
        }
        let start = if i == 0 { 0 } else { self.ends[i - 1] as usize };
        &self.params[start..self.ends[i] as usize]
    }

    /// Module `i`, if there is one.
    #[inline]
    pub fn get(&self, i: usize) -> Option<Module<'_>> {
        let symbol = self.symbol(i)?;
        Some(Module {
            symbol,
            params: self.params(i),
        })
    }

    /// The modules in order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = Module<'_>> + '_ {
        self.chars().enumerate().map(move |(i, symbol)| Module {
            symbol,
            params: self.params(i),
        })
    }

    /// Appends a module. A symbol that is not ASCII switches the storage of an ASCII word
    /// to `char`s (the symbols so far are copied once).
    pub fn push(&mut self, symbol: char, params: &[f64]) {
        let parametric = !self.ends.is_empty() || !params.is_empty();
        if parametric && self.ends.is_empty() {
            // The first parameters: every earlier module has none.
            self.ends = vec![0; self.symbols.len()];
        }
        self.symbols.push(symbol);
        if parametric {
            self.params.extend_from_slice(params);
            self.ends.push(self.params.len() as u32);
        }
    }

    /// Removes every module, keeping the allocations.
    pub fn clear(&mut self) {
        self.symbols.clear();
        self.ends.clear();
        self.params.clear();
    }

    /// Reserves room for `modules` more modules and `params` more parameters.
    pub fn reserve(&mut self, modules: usize, params: usize) {
        self.symbols.reserve(modules);
        if !self.ends.is_empty() || params > 0 {
            self.ends.reserve(modules);
            self.params.reserve(params);
        }
    }

    /// The parts, as [`Word::from_parts`] takes them: the symbols as `char`s (a copy when
    /// the word stores bytes), the parameter ends (empty for a non-parametric word) and the
    /// parameters.
    pub fn into_parts(self) -> (Vec<char>, Vec<u32>, Vec<f64>) {
        (self.symbols.into_chars(), self.ends, self.params)
    }

    /// The parts with the symbols in their storage.
    pub(crate) fn into_storage(self) -> (SymbolVec, Vec<u32>, Vec<f64>) {
        (self.symbols, self.ends, self.params)
    }

    /// The heap bytes the word holds (its capacity, not just its length).
    pub fn heap_bytes(&self) -> usize {
        self.symbols.capacity() * self.symbols.symbol_bytes()
            + self.ends.capacity() * size_of::<u32>()
            + self.params.capacity() * size_of::<f64>()
    }
}

impl PartialEq for Word {
    fn eq(&self, other: &Self) -> bool {
        self.symbols() == other.symbols() && self.ends == other.ends && self.params == other.params
    }
}

/// ABOP notation: symbols as they are, parameters in parentheses separated by commas
/// (`B(2)A(4,4)`), numbers in Rust's shortest round-trip form.
impl fmt::Display for Word {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let (false, Some(bytes)) = (self.is_parametric(), self.as_ascii()) {
            // ASCII is UTF-8.
            return f.write_str(core::str::from_utf8(bytes).map_err(|_| fmt::Error)?);
        }
        for m in self.iter() {
            write!(f, "{}", m.symbol)?;
            if !m.params.is_empty() {
                f.write_str("(")?;
                for (k, p) in m.params.iter().enumerate() {
                    if k > 0 {
                        f.write_str(",")?;
                    }
                    write!(f, "{p}")?;
                }
                f.write_str(")")?;
            }
        }
        Ok(())
    }
}

impl fmt::Debug for Word {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Word(\"{self}\")")
    }
}

impl<'a> IntoIterator for &'a Word {
    type Item = Module<'a>;
    type IntoIter = Box<dyn ExactSizeIterator<Item = Module<'a>> + 'a>;

    fn into_iter(self) -> Self::IntoIter {
        Box::new(self.iter())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_start_on_the_first_parametric_module() {
        let mut w = Word::from_symbols("AB");
        w.push('C', &[1.0, 2.5]);
        w.push('D', &[]);
        assert_eq!(w.len(), 4);
        assert!(w.params(0).is_empty());
        assert_eq!(w.params(2), &[1.0, 2.5]);
        assert!(w.params(3).is_empty());
        assert_eq!(w.to_string(), "ABC(1,2.5)D");
    }

    #[test]
    fn the_first_module_keeps_its_parameters() {
        let mut w = Word::new();
        w.push('F', &[2.5]);
        w.push('G', &[]);
        assert_eq!(w.params(0), &[2.5]);
        assert_eq!(w.to_string(), "F(2.5)G");
    }

    #[test]
    fn parts_that_do_not_fit_are_refused() {
        assert!(Word::from_parts(vec!['A'], vec![], vec![1.0]).is_none());
        assert!(Word::from_parts(vec!['A', 'B'], vec![1], vec![1.0]).is_none());
        assert!(Word::from_parts(vec!['A', 'B'], vec![2, 1], vec![1.0, 2.0]).is_none());
        let w = Word::from_parts(vec!['A', 'B'], vec![1, 1], vec![3.0]).expect("fits");
        assert_eq!(w.to_string(), "A(3)B");
    }

    #[test]
    fn ascii_words_take_a_byte_a_symbol() {
        let w = Word::from_symbols("F[+F]F");
        assert_eq!(w.as_ascii(), Some(&b"F[+F]F"[..]));
        let parts = Word::from_parts("F[+F]F".chars().collect(), vec![], vec![]).expect("fits");
        assert_eq!(parts.as_ascii(), Some(&b"F[+F]F"[..]));
        assert_eq!(parts, w);
        let mut grown = Word::new();
        for c in "F[+F]F".chars() {
            grown.push(c, &[]);
        }
        assert!(grown.heap_bytes() < 4 * grown.len() + 64);
        assert_eq!(grown, w);
    }

    #[test]
    fn a_unicode_symbol_widens_the_storage_and_keeps_the_word() {
        let mut w = Word::from_symbols("F+F");
        w.push('\u{2212}', &[]);
        w.push('F', &[2.0]);
        assert!(w.as_ascii().is_none());
        assert!(matches!(w.symbols(), SymbolSlice::Chars(_)));
        assert_eq!(w.to_string(), "F+F\u{2212}F(2)");
        assert_eq!(w.symbol(3), Some('\u{2212}'));
        assert_eq!(w.symbol(5), None);
        assert_eq!(w.chars().rev().collect::<String>(), "F\u{2212}F+F");
        assert!(w.symbols().contains('\u{2212}') && !w.symbols().contains('-'));
        let (symbols, ends, params) = w.clone().into_parts();
        assert_eq!(Word::from_parts(symbols, ends, params), Some(w));
    }

    #[test]
    fn equality_compares_symbols_not_storage() {
        let bytes = SymbolSlice::Ascii(b"AB");
        let chars = SymbolSlice::Chars(&['A', 'B']);
        assert_eq!(bytes, chars);
        assert_ne!(bytes, SymbolSlice::Chars(&['A', 'C']));
        assert_ne!(bytes, SymbolSlice::Chars(&['A']));
        let narrow = Word::from_symbols("AB");
        let wide =
            Word::from_storage(SymbolVec::Chars(vec!['A', 'B']), vec![], vec![]).expect("fits");
        assert_eq!(narrow, wide);
        assert_eq!(wide.to_string(), "AB");
    }
}

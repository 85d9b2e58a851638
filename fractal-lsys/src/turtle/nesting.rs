//! What the 2D and 3D interpreters share: the `[ ]` stack, the open `{ }` polygons, the
//! error latch of incremental feeding and the loop over a word's modules.
//!
//! Generic over the saved state `S` ([`TurtleState2`](crate::TurtleState2) or
//! [`TurtleState3`](crate::TurtleState3)) and the vertex type `V` (`DVec2` or `DVec3`), so
//! each interpreter gets its own monomorphised, inlined copy.

use super::limits::check_room;
use crate::{Error, SymbolSlice, Word};

/// A polygon between `{` and `}`: its vertices so far, the colour index and bracket depth at
/// `{`, and the module index of the `{`.
#[derive(Clone, Debug)]
pub(crate) struct OpenPolygon<V> {
    pub(crate) vertices: Vec<V>,
    pub(crate) colour: u16,
    pub(crate) depth: u32,
    index: usize,
}

/// The bracket stack and the open polygons of one interpretation.
#[derive(Debug)]
pub(crate) struct Nesting<S, V> {
    /// The states saved by `[`, with the module index of each `[`.
    saved: Vec<(S, usize)>,
    open: Vec<OpenPolygon<V>>,
    /// The vertices of every polygon recorded so far, open or closed.
    polygon_vertices: usize,
}

impl<S: Copy, V: Copy + PartialEq> Nesting<S, V> {
    pub(crate) fn new() -> Self {
        Self {
            saved: Vec::new(),
            open: Vec::new(),
            polygon_vertices: 0,
        }
    }

    /// The bracket depth (< `limits.depth` <= `MAX_DEPTH`, so it fits in `u32`).
    #[inline(always)]
    pub(crate) fn depth(&self) -> u32 {
        self.saved.len() as u32
    }

    /// `[`: saves `state`.
    #[inline(always)]
    pub(crate) fn push(&mut self, state: S, index: usize, limit: usize) -> Result<(), Error> {
        check_room("bracket depth", self.saved.len(), limit)?;
        self.saved.push((state, index));
        Ok(())
    }

    /// `]`: the state saved by the matching `[`.
    #[inline(always)]
    pub(crate) fn pop(&mut self, symbol: char, index: usize) -> Result<S, Error> {
        match self.saved.pop() {
            Some((s, _)) => Ok(s),
            None => Err(Error::Unbalanced { symbol, index }),
        }
    }

    /// Whether a polygon is open (so moves record vertices).
    #[inline(always)]
    pub(crate) fn in_polygon(&self) -> bool {
        !self.open.is_empty()
    }

    /// `{`: opens a polygon with the current colour at the current depth.
    pub(crate) fn start_polygon(
        &mut self,
        colour: u16,
        index: usize,
        limit: usize,
    ) -> Result<(), Error> {
        check_room("polygon nesting", self.open.len(), limit)?;
        let depth = self.depth();
        self.open.push(OpenPolygon {
            vertices: Vec::new(),
            colour,
            depth,
            index,
        });
        Ok(())
    }

    /// `}`: closes the innermost polygon, dropping a last vertex equal to the first; `None`
    /// when fewer than 3 vertices remain (the polygon is dropped).
    pub(crate) fn end_polygon(
        &mut self,
        symbol: char,
        index: usize,
    ) -> Result<Option<OpenPolygon<V>>, Error> {
        let Some(mut p) = self.open.pop() else {
            return Err(Error::Unbalanced { symbol, index });
        };
        if p.vertices.len() > 1 && p.vertices.first() == p.vertices.last() {
            p.vertices.pop();
            self.polygon_vertices -= 1;
        }
        if p.vertices.len() >= 3 {
            Ok(Some(p))
        } else {
            self.polygon_vertices -= p.vertices.len();
            Ok(None)
        }
    }

    /// Records `position` as a vertex of the innermost open polygon (if any), unless it
    /// repeats the previous vertex.
    pub(crate) fn record_vertex(&mut self, position: V, limit: usize) -> Result<(), Error> {
        let Some(p) = self.open.last_mut() else {
            return Ok(());
        };
        if p.vertices.last() == Some(&position) {
            return Ok(());
        }
        check_room("polygon vertices", self.polygon_vertices, limit)?;
        p.vertices.push(position);
        self.polygon_vertices += 1;
        Ok(())
    }

    /// At the end of the word: [`Error::Unbalanced`] for the earliest `[` or `{` still open.
    pub(crate) fn check_closed(&self) -> Result<(), Error> {
        let bracket = self.saved.first().map(|s| ('[', s.1));
        let polygon = self.open.first().map(|p| ('{', p.index));
        let unclosed = match (bracket, polygon) {
            (Some(b), Some(p)) => Some(if b.1 < p.1 { b } else { p }),
            (b, p) => b.or(p),
        };
        match unclosed {
            Some((symbol, index)) => Err(Error::Unbalanced { symbol, index }),
            None => Ok(()),
        }
    }
}

/// The module count and error latch of an incremental interpreter: after an error, every
/// later call returns the same error.
#[derive(Debug, Default)]
pub(crate) struct Progress {
    pub(crate) next_index: usize,
    failed: Option<Error>,
}

impl Progress {
    /// The index of the module about to be fed, or the earlier error.
    pub(crate) fn next(&mut self) -> Result<usize, Error> {
        if let Some(e) = &self.failed {
            return Err(e.clone());
        }
        let index = self.next_index;
        self.next_index += 1;
        Ok(index)
    }

    /// Passes `result` on, remembering an error.
    pub(crate) fn record(&mut self, result: Result<(), Error>) -> Result<(), Error> {
        if let Err(e) = &result {
            self.failed = Some(e.clone());
        }
        result
    }

    /// The earlier error, if any (taken: for the interpreter's `finish`).
    pub(crate) fn finish(&mut self) -> Result<(), Error> {
        self.failed.take().map_or(Ok(()), Err)
    }
}

/// An interpreter that reads one module at a time.
pub(crate) trait ApplyModule {
    /// Interprets the module at `index`. Implementations are `#[inline(always)]`, so that
    /// [`for_each_module`] compiles to the interpreter's own loop.
    fn apply_module(&mut self, index: usize, symbol: char, params: &[f64]) -> Result<(), Error>;
}

/// Feeds every module of `word` to `it`, stopping at the first error. The storage of the
/// symbols and whether there are parameters are matched once, so each of the four cases is
/// a loop of its own over a plain slice (a word without parameters gets constant empty
/// parameters).
#[inline(always)]
pub(crate) fn for_each_module<A: ApplyModule>(it: &mut A, word: &Word) -> Result<(), Error> {
    match word.symbols() {
        SymbolSlice::Ascii(s) => feed_all(it, word, s),
        SymbolSlice::Chars(s) => feed_all(it, word, s),
    }
}

#[inline(always)]
fn feed_all<A: ApplyModule, S: Copy + Into<char>>(
    it: &mut A,
    word: &Word,
    symbols: &[S],
) -> Result<(), Error> {
    if word.is_parametric() {
        for (i, &c) in symbols.iter().enumerate() {
            it.apply_module(i, c.into(), word.params(i))?;
        }
    } else {
        for (i, &c) in symbols.iter().enumerate() {
            it.apply_module(i, c.into(), &[])?;
        }
    }
    Ok(())
}

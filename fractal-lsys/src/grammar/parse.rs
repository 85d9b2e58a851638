//! The grammar text parser (the format is described in the [module docs](super)).
//!
//! The text is read line by line. A first pass handles the directives in order (constants
//! are evaluated as they are defined, so a definition sees the constants above it); a second
//! pass parses the axiom and the productions, which see every constant.

use super::buf::Buf;
use super::constants::Constants;
use super::context::Ignore;
use super::cursor::{Cursor, grammar_error, quote, saturate};
use super::expr::{Expr, Scope, parse_expr};
use super::rules::{Pat, Production, SuccModule};
use super::{MAX_FORMAL_PARAMS, MAX_GRAMMAR_BYTES, MAX_MODULE_PARAMS, MAX_PRODUCTIONS};
use crate::error::{Error, Position};
use crate::word::Word;

/// Everything a grammar text says, before the productions are grouped.
#[derive(Debug)]
pub(super) struct Parsed {
    pub(super) name: Option<String>,
    pub(super) iterations: Option<u32>,
    pub(super) angle: Option<f64>,
    pub(super) ignore: Vec<char>,
    pub(super) draw: Option<Vec<char>>,
    pub(super) moves: Option<Vec<char>>,
    pub(super) seed: Option<u64>,
    pub(super) constants: Constants,
    pub(super) axiom: Word,
    pub(super) productions: Vec<Production>,
}

/// The directive keys, with their aliases.
const KEYS: &[&str] = &[
    "name",
    "n",
    "iterations",
    "angle",
    "delta",
    "δ",
    "ignore",
    "define",
    "seed",
    "draw",
    "move",
    "axiom",
    "ω",
];

const KEY_LIST: &str = "a key (`name`, `n`, `iterations`, `angle`, `delta`, `ignore`, `define`, `seed`, `draw`, `move`, `axiom`, `ω`) or a production";

/// The characters that are grammar punctuation and never symbols.
fn is_punctuation(c: char) -> bool {
    matches!(c, '(' | ')' | ',' | ':' | '#')
}

/// Maps the typographic characters of ABOP to their ASCII spelling, one to one (so columns
/// do not move): `−` to `-`, `∧` to `^`, `’` to `'`.
fn normalise(line: &str) -> Vec<char> {
    line.chars()
        .map(|c| match c {
            '\u{2212}' => '-',
            '\u{2227}' => '^',
            '\u{2019}' => '\'',
            _ => c,
        })
        .collect()
}

fn starts_with(chars: &[char], word: &str) -> bool {
    word.chars()
        .enumerate()
        .all(|(k, w)| chars.get(k) == Some(&w))
}

/// A line to parse in the second pass.
#[derive(Clone, Copy, Debug)]
struct Pending {
    line: usize,
    start: usize,
    /// Where the item starts (its label, for a labelled production).
    position: Position,
}

#[derive(Debug, Default)]
struct State {
    name: Option<String>,
    iterations: Option<u32>,
    angle: Option<f64>,
    ignore: Vec<char>,
    draw: Option<Vec<char>>,
    moves: Option<Vec<char>>,
    seed: Option<u64>,
    constants: Constants,
    axiom: Option<Pending>,
    productions: Vec<Pending>,
}

/// Parses a grammar text.
pub(super) fn parse(text: &str) -> Result<Parsed, Error> {
    if text.len() > MAX_GRAMMAR_BYTES {
        return Err(Error::LimitExceeded {
            what: "grammar text (bytes)",
            limit: MAX_GRAMMAR_BYTES as u64,
            requested: u64::try_from(text.len()).unwrap_or(u64::MAX),
        });
    }
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let lines: Vec<Vec<char>> = text
        .split('\n')
        .map(|l| normalise(l.strip_suffix('\r').unwrap_or(l)))
        .collect();
    let mut state = State::default();
    for (k, chars) in lines.iter().enumerate() {
        first_pass(&mut state, chars, saturate(k + 1), k)?;
    }
    let Some(axiom_at) = state.axiom else {
        let last = lines.last().map_or(0, Vec::len);
        return Err(grammar_error(
            Position {
                line: saturate(lines.len()),
                column: saturate(last + 1),
            },
            "the grammar has no axiom (`axiom:` or `ω:`)",
        ));
    };
    let constants = state.constants;
    let line_of = |p: Pending| {
        let chars = lines.get(p.line).map_or(&[][..], Vec::as_slice);
        (chars, saturate(p.line + 1))
    };
    let (chars, number) = line_of(axiom_at);
    let chars = strip_comment(chars, 0);
    let axiom = parse_axiom(&mut Cursor::new(chars, number, axiom_at.start), &constants)?;
    let mut productions = Vec::with_capacity(state.productions.len());
    for p in &state.productions {
        let (chars, number) = line_of(*p);
        let chars = strip_comment(chars, 0);
        let mut cur = Cursor::new(chars, number, p.start);
        productions.push(parse_production(&mut cur, p.position, &constants)?);
    }
    let ignored = Ignore::new(&state.ignore);
    for p in &productions {
        for pat in p.left.iter().chain(&p.right) {
            if let Pat::Module { symbol, .. } = *pat
                && ignored.contains(symbol)
            {
                return Err(grammar_error(
                    p.position,
                    format!(
                        "the context symbol {} is in the ignore list, so this context could never match",
                        quote(symbol)
                    ),
                ));
            }
        }
    }
    Ok(Parsed {
        name: state.name,
        iterations: state.iterations,
        angle: state.angle,
        ignore: state.ignore,
        draw: state.draw,
        moves: state.moves,
        seed: state.seed,
        constants,
        axiom,
        productions,
    })
}

/// The line up to its comment: the first `#` at or after `from`.
fn strip_comment(chars: &[char], from: usize) -> &[char] {
    let from = from.min(chars.len());
    match chars[from..].iter().position(|&c| c == '#') {
        Some(k) => &chars[..from + k],
        None => chars,
    }
}

fn duplicate(position: Position, what: &str) -> Error {
    grammar_error(position, format!("a second `{what}` line"))
}

fn first_pass(state: &mut State, chars: &[char], number: u32, line: usize) -> Result<(), Error> {
    let Some(first) = chars.iter().position(|c| !c.is_whitespace()) else {
        return Ok(());
    };
    let rest = &chars[first..];
    // ABOP's preprocessor-style directives.
    for (directive, key) in [("#define", "define"), ("#ignore", "ignore")] {
        let n = directive.chars().count();
        if starts_with(rest, directive)
            && rest
                .get(n)
                .is_none_or(|c| c.is_whitespace() || *c == ':' || *c == '=')
        {
            let chars = strip_comment(chars, first + n);
            let mut cur = Cursor::new(chars, number, first + n);
            cur.skip_ws();
            if key == "ignore" && cur.peek() == Some(':') {
                cur.bump();
            }
            let at = Position {
                line: number,
                column: saturate(first + 1),
            };
            return directive_value(state, key, &mut cur, line, at);
        }
    }
    let chars = strip_comment(chars, 0);
    let rest = &chars[first.min(chars.len())..];
    if rest.is_empty() {
        return Ok(());
    }
    // `key:`
    let word_len = rest.iter().take_while(|c| c.is_alphabetic()).count();
    let after_word = rest[word_len..].iter().position(|c| !c.is_whitespace());
    let colon_follows = after_word.is_some_and(|k| rest[word_len + k] == ':');
    if word_len > 0 && colon_follows {
        let word: String = rest[..word_len].iter().collect();
        let colon = first + word_len + after_word.unwrap_or(0);
        if let Some(key) = KEYS.iter().find(|k| **k == word) {
            let mut cur = Cursor::new(chars, number, colon + 1);
            let at = Position {
                line: number,
                column: saturate(first + 1),
            };
            return directive_value(state, key, &mut cur, line, at);
        }
        let has_arrow = rest.windows(2).any(|w| w[0] == '-' && w[1] == '>') || rest.contains(&'→');
        if word_len > 1 && !has_arrow {
            return Err(Error::Parse {
                position: Position {
                    line: number,
                    column: saturate(first + 1),
                },
                expected: KEY_LIST.to_owned(),
                found: format!("`{word}`"),
            });
        }
    }
    // `p<digits>:` labels a production.
    let position = Position {
        line: number,
        column: saturate(first + 1),
    };
    let mut start = first;
    if rest.first() == Some(&'p') {
        let digits = rest[1..].iter().take_while(|c| c.is_ascii_digit()).count();
        if digits > 0 {
            let after = &rest[1 + digits..];
            if let Some(k) = after.iter().position(|c| !c.is_whitespace())
                && after[k] == ':'
            {
                start = first + 1 + digits + k + 1;
            }
        }
    }
    if state.productions.len() >= MAX_PRODUCTIONS {
        return Err(Error::LimitExceeded {
            what: "productions in a grammar",
            limit: MAX_PRODUCTIONS as u64,
            requested: MAX_PRODUCTIONS as u64 + 1,
        });
    }
    state.productions.push(Pending {
        line,
        start,
        position,
    });
    Ok(())
}

/// Handles the value of a directive, the cursor just after its `:` (or after `#define` /
/// `#ignore`).
fn directive_value(
    state: &mut State,
    key: &str,
    cur: &mut Cursor<'_>,
    line: usize,
    key_position: Position,
) -> Result<(), Error> {
    cur.skip_ws();
    match key {
        "name" => {
            if state.name.is_some() {
                return Err(duplicate(key_position, "name"));
            }
            let text: String = cur.rest().iter().collect();
            state.name = Some(text.trim().to_owned());
            Ok(())
        }
        "n" | "iterations" => {
            if state.iterations.is_some() {
                return Err(duplicate(key_position, "n"));
            }
            let v = whole_number(cur, u64::from(u32::MAX), "a number of derivation steps")?;
            state.iterations = Some(u32::try_from(v).unwrap_or(u32::MAX));
            Ok(())
        }
        "seed" => {
            if state.seed.is_some() {
                return Err(duplicate(key_position, "seed"));
            }
            state.seed = Some(whole_number(cur, u64::MAX, "a seed (a whole number)")?);
            Ok(())
        }
        "angle" | "delta" | "δ" => {
            if state.angle.is_some() {
                return Err(duplicate(key_position, "angle"));
            }
            let position = cur.position();
            let v = constant_expr(cur, &state.constants)?;
            end_of_line(cur)?;
            if !v.is_finite() {
                return Err(grammar_error(
                    position,
                    format!("the angle must be finite, got {v}"),
                ));
            }
            state.angle = Some(v);
            Ok(())
        }
        "ignore" => {
            let symbols = symbol_list(cur)?;
            state.ignore.extend(symbols);
            Ok(())
        }
        "draw" => {
            let symbols = symbol_list(cur)?;
            state.draw.get_or_insert_with(Vec::new).extend(symbols);
            Ok(())
        }
        "move" => {
            let symbols = symbol_list(cur)?;
            state.moves.get_or_insert_with(Vec::new).extend(symbols);
            Ok(())
        }
        "define" => define(state, cur),
        // "axiom" | "ω"
        _ => {
            if state.axiom.is_some() {
                return Err(duplicate(key_position, "axiom"));
            }
            state.axiom = Some(Pending {
                line,
                start: cur.index(),
                position: key_position,
            });
            Ok(())
        }
    }
}

fn end_of_line(cur: &mut Cursor<'_>) -> Result<(), Error> {
    cur.skip_ws();
    if cur.at_end() {
        Ok(())
    } else {
        Err(cur.expected("end of line"))
    }
}

fn whole_number(cur: &mut Cursor<'_>, max: u64, what: &str) -> Result<u64, Error> {
    let position = cur.position();
    let mut value: u64 = 0;
    let mut digits = 0usize;
    while let Some(d) = cur.peek().and_then(|c| c.to_digit(10)) {
        cur.bump();
        digits += 1;
        value = match value
            .checked_mul(10)
            .and_then(|v| v.checked_add(u64::from(d)))
        {
            Some(v) if v <= max => v,
            _ => {
                return Err(Error::Parse {
                    position,
                    expected: format!("{what} up to {max}"),
                    found: "a larger number".to_owned(),
                });
            }
        };
    }
    if digits == 0 {
        return Err(cur.expected(what));
    }
    end_of_line(cur)?;
    Ok(value)
}

fn constant_expr(cur: &mut Cursor<'_>, constants: &Constants) -> Result<f64, Error> {
    let e = parse_expr(
        cur,
        Scope {
            formals: &[],
            constants,
        },
    )?;
    // Without formal parameters every expression is folded to a number.
    Ok(e.constant().unwrap_or(f64::NAN))
}

/// Reads an identifier at the cursor.
fn identifier(cur: &mut Cursor<'_>, what: &str) -> Result<String, Error> {
    if !cur.peek().is_some_and(|c| c.is_alphabetic() || c == '_') {
        return Err(cur.expected(what));
    }
    let mut name = String::new();
    while let Some(c) = cur.peek().filter(|c| c.is_alphanumeric() || *c == '_') {
        cur.bump();
        name.push(c);
    }
    Ok(name)
}

fn define(state: &mut State, cur: &mut Cursor<'_>) -> Result<(), Error> {
    let position = cur.position();
    let name = identifier(cur, "a constant name")?;
    cur.skip_ws();
    if cur.peek() == Some('=') {
        cur.bump();
    }
    cur.skip_ws();
    let value_position = cur.position();
    let value = constant_expr(cur, &state.constants)?;
    end_of_line(cur)?;
    if state.constants.contains(&name) {
        return Err(grammar_error(
            position,
            format!("the constant `{name}` is defined twice"),
        ));
    }
    if !value.is_finite() {
        return Err(grammar_error(
            value_position,
            format!("the constant `{name}` must be finite, got {value}"),
        ));
    }
    state.constants.insert(name, value);
    Ok(())
}

/// A list of symbols, whitespace between them optional.
fn symbol_list(cur: &mut Cursor<'_>) -> Result<Vec<char>, Error> {
    let mut out = Vec::new();
    loop {
        cur.skip_ws();
        let Some(c) = cur.peek() else {
            return Ok(out);
        };
        if is_punctuation(c) {
            return Err(cur.expected("a symbol"));
        }
        if matches!(c, '[' | ']') {
            return Err(grammar_error(
                cur.position(),
                "brackets cannot be in a symbol list",
            ));
        }
        cur.bump();
        out.push(c);
    }
}

/// A module parsed from an axiom or a successor.
struct ParsedModule {
    symbol: char,
    args: Vec<(Expr, Position)>,
}

/// A sequence of modules with argument expressions, to the end of the line, with balanced
/// `[` `]`.
fn parse_modules(
    cur: &mut Cursor<'_>,
    scope: Scope<'_>,
    what: &str,
) -> Result<Vec<ParsedModule>, Error> {
    let mut out = Vec::new();
    let mut open: Vec<Position> = Vec::new();
    loop {
        cur.skip_ws();
        let Some(c) = cur.peek() else {
            break;
        };
        if is_punctuation(c) {
            return Err(cur.expected("a symbol"));
        }
        let position = cur.position();
        cur.bump();
        match c {
            '[' => open.push(position),
            ']' if open.pop().is_none() => {
                return Err(grammar_error(
                    position,
                    format!("unbalanced `]` in the {what}: no `[` before it"),
                ));
            }
            _ => {}
        }
        let mut args = Vec::new();
        cur.skip_ws();
        if cur.peek() == Some('(') {
            cur.bump();
            loop {
                cur.skip_ws();
                let arg_position = cur.position();
                let e = parse_expr(cur, scope)?;
                if args.len() == MAX_MODULE_PARAMS {
                    return Err(grammar_error(
                        arg_position,
                        format!("a module may have at most {MAX_MODULE_PARAMS} parameters"),
                    ));
                }
                if let Some(v) = e.constant()
                    && !v.is_finite()
                {
                    return Err(grammar_error(
                        arg_position,
                        format!(
                            "parameter {} of {} in the {what} is {v}, which is not finite",
                            args.len() + 1,
                            quote(c)
                        ),
                    ));
                }
                args.push((e, arg_position));
                if cur.list_separator()? {
                    break;
                }
            }
        }
        out.push(ParsedModule { symbol: c, args });
    }
    if let Some(position) = open.pop() {
        return Err(grammar_error(
            position,
            format!("unbalanced `[` in the {what}: it is never closed"),
        ));
    }
    Ok(out)
}

fn parse_axiom(cur: &mut Cursor<'_>, constants: &Constants) -> Result<Word, Error> {
    cur.skip_ws();
    if cur.at_end() {
        return Err(cur.expected("an axiom of at least one module"));
    }
    let modules = parse_modules(
        cur,
        Scope {
            formals: &[],
            constants,
        },
        "axiom",
    )?;
    let parametric = modules.iter().any(|m| !m.args.is_empty());
    let ascii = modules.iter().all(|m| m.symbol.is_ascii());
    let mut word = Buf::new(parametric, ascii);
    let mut params = Vec::new();
    for m in modules {
        params.clear();
        // Without formal parameters every argument is folded (and checked) already.
        params.extend(m.args.iter().map(|(e, _)| e.constant().unwrap_or(f64::NAN)));
        word.push(m.symbol, &params);
    }
    word.into_word()
}

/// A pattern item with where it is.
type Located = (Pat, Position);

/// Reads context or predecessor modules up to `<`, `>`, `:`, a probability or the arrow.
fn parse_pattern(
    cur: &mut Cursor<'_>,
    formals: &mut Vec<String>,
    brackets: bool,
) -> Result<Vec<Located>, Error> {
    let mut out = Vec::new();
    loop {
        cur.skip_ws();
        let Some(c) = cur.peek() else {
            return Ok(out);
        };
        if matches!(c, '<' | '>' | ':' | '(') || cur.at_arrow() {
            return Ok(out);
        }
        let position = cur.position();
        if matches!(c, '[' | ']') {
            if !brackets {
                return Err(grammar_error(
                    position,
                    "brackets cannot be a predecessor or part of a left context",
                ));
            }
            cur.bump();
            out.push((if c == '[' { Pat::Open } else { Pat::Close }, position));
            continue;
        }
        if is_punctuation(c) {
            return Err(cur.expected("a symbol"));
        }
        cur.bump();
        // At most MAX_FORMAL_PARAMS = 256 formal parameters, far below u16::MAX.
        let slot = u16::try_from(formals.len()).unwrap_or(u16::MAX);
        let mut arity = 0u8;
        // Formal parameters follow the symbol immediately: `A(x,y)`. A parenthesis after
        // whitespace, or around something other than a name, is a probability.
        let formal_list = cur.peek() == Some('(')
            && cur
                .peek_at(1)
                .map(|_| {
                    let mut look = *cur;
                    look.bump();
                    look.peek_past_ws()
                })
                .is_some_and(|n| n.is_some_and(|n| n.is_alphabetic() || n == '_'));
        if formal_list {
            cur.bump();
            loop {
                cur.skip_ws();
                let name_position = cur.position();
                let name = identifier(cur, "a formal parameter name")?;
                if formals.len() == MAX_FORMAL_PARAMS {
                    return Err(grammar_error(
                        name_position,
                        format!(
                            "a production may have at most {MAX_FORMAL_PARAMS} formal parameters"
                        ),
                    ));
                }
                if formals.contains(&name) {
                    return Err(grammar_error(
                        name_position,
                        format!("the formal parameter `{name}` appears twice in this production"),
                    ));
                }
                if usize::from(arity) == MAX_MODULE_PARAMS {
                    return Err(grammar_error(
                        name_position,
                        format!("a module may have at most {MAX_MODULE_PARAMS} parameters"),
                    ));
                }
                formals.push(name);
                arity += 1;
                if cur.list_separator()? {
                    break;
                }
            }
        }
        out.push((
            Pat::Module {
                symbol: c,
                arity,
                slot,
            },
            position,
        ));
    }
}

fn parse_production(
    cur: &mut Cursor<'_>,
    position: Position,
    constants: &Constants,
) -> Result<Production, Error> {
    cur.skip_ws();
    let lhs_start = cur.index();
    let mut formals: Vec<String> = Vec::new();
    let first = parse_pattern(cur, &mut formals, false)?;
    let (left, pred_items) = if cur.peek() == Some('<') {
        if first.is_empty() {
            return Err(cur.expected("a left context before `<`"));
        }
        cur.bump();
        let pred = parse_pattern(cur, &mut formals, false)?;
        (first, pred)
    } else {
        (Vec::new(), first)
    };
    let (pred, arity, pred_slot) = match pred_items.as_slice() {
        [
            (
                Pat::Module {
                    symbol,
                    arity,
                    slot,
                },
                _,
            ),
        ] => (*symbol, *arity, *slot),
        [] => return Err(cur.expected("a predecessor symbol")),
        [_, (_, second), ..] => {
            return Err(Error::Parse {
                position: *second,
                expected: if left.is_empty() {
                    "`<`, `>`, `:`, a probability `(p)` or `->` after the predecessor".to_owned()
                } else {
                    "`>`, `:`, a probability `(p)` or `->` after the predecessor".to_owned()
                },
                found: "another symbol".to_owned(),
            });
        }
        [(_, at)] => {
            return Err(grammar_error(*at, "brackets are never rewritten"));
        }
    };
    let mut right = Vec::new();
    cur.skip_ws();
    if cur.peek() == Some('>') {
        cur.bump();
        right = parse_pattern(cur, &mut formals, true)?;
        if right.is_empty() {
            return Err(cur.expected("a right context after `>`"));
        }
        let mut open: Vec<Position> = Vec::new();
        for (p, at) in &right {
            match p {
                Pat::Open => open.push(*at),
                Pat::Close => {
                    if open.pop().is_none() {
                        return Err(grammar_error(
                            *at,
                            "unbalanced `]` in the right context: no `[` before it",
                        ));
                    }
                }
                Pat::Module { .. } => {}
            }
        }
        if let Some(at) = open.pop() {
            return Err(grammar_error(
                at,
                "unbalanced `[` in the right context: it is never closed",
            ));
        }
    }
    let scope = Scope {
        formals: &formals,
        constants,
    };
    let mut condition = None;
    cur.skip_ws();
    if cur.peek() == Some(':') {
        cur.bump();
        cur.skip_ws();
        let star_alone = cur.peek() == Some('*') && {
            let mut look = *cur;
            look.bump();
            look.skip_ws();
            look.at_end() || look.at_arrow() || look.peek() == Some('(')
        };
        if star_alone {
            cur.bump();
        } else {
            condition = Some(parse_expr(cur, scope)?);
        }
    }
    cur.skip_ws();
    let lhs_end = cur.index();
    let mut probability = None;
    if cur.peek() == Some('(') {
        let at = cur.position();
        cur.bump();
        let v = constant_expr(cur, constants)?;
        cur.skip_ws();
        if cur.peek() != Some(')') {
            return Err(cur.expected("`)` after the probability"));
        }
        cur.bump();
        if !(0.0..=1.0).contains(&v) {
            return Err(grammar_error(
                at,
                format!("a probability must be between 0 and 1, got {v}"),
            ));
        }
        probability = Some(v);
    }
    cur.skip_ws();
    if !cur.eat_arrow() {
        let expected = if probability.is_some() || condition.is_some() {
            "`->`"
        } else if !right.is_empty() {
            "`:`, a probability `(p)` or `->`"
        } else if !left.is_empty() {
            "`>`, `:`, a probability `(p)` or `->`"
        } else {
            "`<`, `>`, `:`, a probability `(p)` or `->`"
        };
        return Err(cur.expected(expected));
    }
    let modules = parse_modules(cur, scope, "successor")?;
    // The left-hand side without whitespace identifies the production's group.
    let key: String = cur
        .slice(lhs_start, lhs_end)
        .iter()
        .filter(|c| !c.is_whitespace())
        .collect();
    let successor: Vec<SuccModule> = modules
        .into_iter()
        .map(|m| SuccModule {
            symbol: m.symbol,
            args: m.args.into_iter().map(|(e, _)| e).collect(),
        })
        .collect();
    let successor_params = successor.iter().map(|m| m.args.len()).sum();
    let slots = u16::try_from(formals.len()).unwrap_or(u16::MAX);
    Ok(Production {
        position,
        pred,
        arity,
        pred_slot,
        left: left.into_iter().map(|(p, _)| p).collect(),
        right: right.into_iter().map(|(p, _)| p).collect(),
        slots,
        condition,
        probability,
        successor,
        successor_params,
        key,
    })
}

//! Narration Markdown, read once with `pulldown-cmark` and given to every front end in the
//! form it needs: [`blocks`] (paragraphs and list items of styled runs, for the slides and
//! the app) and [`to_html`] (for the exported deck).
//!
//! Raw HTML in a lesson is shown as text, and a link keeps its address in plain view, so
//! an exported deck never loads anything.

use pulldown_cmark::{Event, Options, Parser, Tag, TagEnd};

/// How a run of text is set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Style {
    /// `**strong**`.
    pub strong: bool,
    /// `*emphasis*`.
    pub emphasis: bool,
    /// `` `code` ``.
    pub code: bool,
}

/// Text in one style.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Run {
    /// The text (soft line breaks are spaces).
    pub text: String,
    /// Its style.
    pub style: Style,
}

/// What a block is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BlockKind {
    /// A paragraph.
    Paragraph,
    /// A heading inside the narration.
    Heading,
    /// An item of a list, with its marker (`•` or `3.`) and its nesting depth (1: top level).
    Item {
        /// 0 for a bullet, else the number shown.
        number: u64,
        /// Nesting depth.
        depth: usize,
    },
    /// A code block (each line a run).
    Code,
}

/// A paragraph, heading, list item or code block.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Block {
    /// What it is.
    pub kind: BlockKind,
    /// Its text.
    pub runs: Vec<Run>,
}

impl Block {
    /// The block's text without styles.
    #[must_use]
    pub fn plain(&self) -> String {
        self.runs.iter().map(|r| r.text.as_str()).collect()
    }
}

fn options() -> Options {
    Options::ENABLE_STRIKETHROUGH | Options::ENABLE_TABLES
}

/// The blocks of `md`, in order.
#[must_use]
pub fn blocks(md: &str) -> Vec<Block> {
    let mut out: Vec<Block> = Vec::new();
    let mut current: Option<Block> = None;
    let (mut strong, mut emphasis) = (0u32, 0u32);
    // Open lists: the next item number of each (0 for bullets).
    let mut lists: Vec<Option<u64>> = Vec::new();
    let mut link: Vec<String> = Vec::new();
    let push = |current: &mut Option<Block>, text: &str, style: Style| {
        let block = current.get_or_insert(Block { kind: BlockKind::Paragraph, runs: Vec::new() });
        match block.runs.last_mut() {
            Some(last) if last.style == style => last.text.push_str(text),
            _ => block.runs.push(Run { text: text.to_owned(), style }),
        }
    };
    let finish = |current: &mut Option<Block>, out: &mut Vec<Block>| {
        if let Some(mut b) = current.take() {
            if let Some(last) = b.runs.last_mut() {
                let trimmed = last.text.trim_end().len();
                last.text.truncate(trimmed);
            }
            b.runs.retain(|r| !r.text.is_empty());
            if !b.runs.is_empty() {
                out.push(b);
            }
        }
    };
    for event in Parser::new_ext(md, options()) {
        let style = Style { strong: strong > 0, emphasis: emphasis > 0, code: false };
        match event {
            // A paragraph inside a list item continues the item.
            Event::Start(Tag::Paragraph)
                if current.as_ref().is_none_or(|b| !matches!(b.kind, BlockKind::Item { .. })) =>
            {
                finish(&mut current, &mut out);
            }
            Event::Start(Tag::Heading { .. }) => {
                finish(&mut current, &mut out);
                current = Some(Block { kind: BlockKind::Heading, runs: Vec::new() });
            }
            Event::Start(Tag::CodeBlock(_)) => {
                finish(&mut current, &mut out);
                current = Some(Block { kind: BlockKind::Code, runs: Vec::new() });
            }
            Event::Start(Tag::List(first)) => {
                finish(&mut current, &mut out);
                lists.push(first);
            }
            Event::End(TagEnd::List(_)) => {
                finish(&mut current, &mut out);
                lists.pop();
            }
            Event::Start(Tag::Item) => {
                finish(&mut current, &mut out);
                let depth = lists.len().max(1);
                let number = match lists.last_mut() {
                    Some(Some(n)) => {
                        *n += 1;
                        *n - 1
                    }
                    _ => 0,
                };
                current = Some(Block { kind: BlockKind::Item { number, depth }, runs: Vec::new() });
            }
            Event::End(TagEnd::Paragraph | TagEnd::Heading(_) | TagEnd::CodeBlock | TagEnd::Item) => {
                if current.as_ref().is_some_and(|b| matches!(b.kind, BlockKind::Item { .. }))
                    && matches!(event, Event::End(TagEnd::Paragraph))
                {
                    push(&mut current, " ", style);
                } else {
                    finish(&mut current, &mut out);
                }
            }
            Event::Start(Tag::Strong) => strong += 1,
            Event::End(TagEnd::Strong) => strong = strong.saturating_sub(1),
            Event::Start(Tag::Emphasis) => emphasis += 1,
            Event::End(TagEnd::Emphasis) => emphasis = emphasis.saturating_sub(1),
            Event::Start(Tag::Link { dest_url, .. }) => link.push(dest_url.to_string()),
            Event::End(TagEnd::Link) => {
                if let Some(url) = link.pop() {
                    push(&mut current, &format!(" ({url})"), style);
                }
            }
            Event::Text(t) => {
                if current.as_ref().is_some_and(|b| b.kind == BlockKind::Code) {
                    for line in t.lines() {
                        current.get_or_insert_with(|| Block { kind: BlockKind::Code, runs: Vec::new() });
                        if let Some(b) = current.as_mut() {
                            b.runs.push(Run { text: line.to_owned(), style: Style { code: true, ..style } });
                        }
                    }
                } else {
                    push(&mut current, &t, style);
                }
            }
            Event::Code(t) => push(&mut current, &t, Style { code: true, ..style }),
            Event::Html(t) | Event::InlineHtml(t) | Event::InlineMath(t) | Event::DisplayMath(t) => {
                push(&mut current, &t, style);
            }
            Event::SoftBreak | Event::HardBreak => push(&mut current, " ", style),
            _ => {}
        }
    }
    finish(&mut current, &mut out);
    out
}

/// `md` as an HTML fragment. HTML written in the lesson is escaped, not passed through, and
/// links become their text followed by the address: the fragment refers to nothing.
#[must_use]
pub fn to_html(md: &str) -> String {
    let mut urls = Vec::new();
    let mut events = Vec::new();
    for e in Parser::new_ext(md, options()) {
        match e {
            Event::Html(t) | Event::InlineHtml(t) => events.push(Event::Text(t)),
            Event::Start(Tag::Link { dest_url, .. } | Tag::Image { dest_url, .. }) => urls.push(dest_url),
            Event::End(TagEnd::Link | TagEnd::Image) => {
                if let Some(url) = urls.pop() {
                    events.push(Event::Text(format!(" ({url})").into()));
                }
            }
            other => events.push(other),
        }
    }
    let mut html = String::new();
    pulldown_cmark::html::push_html(&mut html, events.into_iter());
    html
}

/// Escapes text for HTML element content and attribute values.
#[must_use]
pub fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paragraphs_items_and_styles_are_kept_apart() {
        let b = blocks("One *two*\nthree.\n\n- first **bold**\n- second\n\n1. a\n2. b\n");
        assert_eq!(b.len(), 5, "{b:#?}");
        assert_eq!(b[0].plain(), "One two three.");
        assert_eq!(
            b[0].runs[1],
            Run { text: "two".into(), style: Style { emphasis: true, ..Style::default() } }
        );
        assert_eq!(b[1].kind, BlockKind::Item { number: 0, depth: 1 });
        assert!(b[1].runs.iter().any(|r| r.style.strong && r.text == "bold"));
        assert_eq!(b[3].kind, BlockKind::Item { number: 1, depth: 1 });
        assert_eq!(b[4].kind, BlockKind::Item { number: 2, depth: 1 });
        assert_eq!(b[4].plain(), "b");
    }

    #[test]
    fn html_and_links_never_reach_the_deck_as_markup() {
        let html = to_html("See <img src=\"http://x/y.png\"> and [the notes](https://example.org/n).");
        assert!(!html.contains("<img"), "{html}");
        assert!(html.contains("&lt;img"), "{html}");
        assert!(!html.contains("href"), "{html}");
        assert!(html.contains("the notes (https://example.org/n)"), "{html}");
        let b = blocks("[the notes](https://example.org/n)");
        assert_eq!(b[0].plain(), "the notes (https://example.org/n)");
    }

    #[test]
    fn escaping_covers_the_five_characters() {
        assert_eq!(
            escape_html(r#"<a href="x">'&'</a>"#),
            "&lt;a href=&quot;x&quot;&gt;&#39;&amp;&#39;&lt;/a&gt;"
        );
    }
}

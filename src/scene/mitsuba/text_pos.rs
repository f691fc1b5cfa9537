//! Line and column of a byte offset in O(log n) after one O(n) pass.
//!
//! roxmltree's `Document::text_pos_at` rescans the text from its start on every call (its own
//! docs: "very expensive, use only for errors"); the reader locates every element and attribute,
//! so a scene of n elements cost O(n²) (5000 one-line `<integer>`s: 16 s under the fuzzer). This
//! index gives the same answer: line = 1 + the number of `\n` bytes before the offset, column =
//! 1 + the number of chars between the line start and the offset.

/// Bytes per stored char count: memory is one `usize` per `STRIDE` bytes, a query counts at
/// most `2 * STRIDE` bytes.
const STRIDE: usize = 64;

/// Line starts and running char counts of one text.
pub struct TextIndex<'a> {
    text: &'a str,
    /// Byte offset of each line's first byte (0, then one past every `\n`).
    line_starts: Vec<usize>,
    /// `chars[k]`: the number of chars in `text[..k * STRIDE]`.
    chars: Vec<usize>,
}

fn is_char_start(b: u8) -> bool {
    // UTF-8 continuation bytes are 0b10xx_xxxx
    (b as i8) >= -0x40
}

impl<'a> TextIndex<'a> {
    /// Index `text` (one pass).
    pub fn new(text: &'a str) -> Self {
        let b = text.as_bytes();
        let mut line_starts = vec![0];
        line_starts.extend(b.iter().enumerate().filter(|&(_, &c)| c == b'\n').map(|(i, _)| i + 1));
        let mut chars = Vec::with_capacity(b.len() / STRIDE + 2);
        chars.push(0);
        for chunk in b.chunks(STRIDE) {
            let before = chars[chars.len() - 1];
            chars.push(before + chunk.iter().filter(|&&c| is_char_start(c)).count());
        }
        TextIndex { text, line_starts, chars }
    }

    fn chars_before(&self, pos: usize) -> usize {
        let k = pos / STRIDE;
        let tail = &self.text.as_bytes()[k * STRIDE..pos];
        self.chars[k] + tail.iter().filter(|&&c| is_char_start(c)).count()
    }

    /// 1-based `(line, column)` of byte offset `pos` (clamped to the text's length), as
    /// roxmltree's `text_pos_at` counts them.
    pub fn pos(&self, pos: usize) -> (usize, usize) {
        let pos = pos.min(self.text.len());
        let line = self.line_starts.partition_point(|&s| s <= pos);
        let start = self.line_starts[line - 1];
        (line, self.chars_before(pos) - self.chars_before(start) + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_roxmltree_at_every_offset() {
        let mut text = String::from("<scene version=\"3.0.0\">\r\n  <!-- ΔΔ 中文 🦀 -->\n\n");
        for i in 0..40 {
            text.push_str(&format!(
                "<integer name=\"é{i}\" value=\"{i}\"/>{}",
                if i % 7 == 0 { "\n" } else { " " }
            ));
        }
        text.push_str("</scene>");
        let doc = roxmltree::Document::parse(&text).unwrap();
        let idx = TextIndex::new(&text);
        for pos in (0..=text.len() + 3).filter(|&p| p > text.len() || text.is_char_boundary(p)) {
            let want = doc.text_pos_at(pos);
            assert_eq!(idx.pos(pos), (want.row as usize, want.col as usize), "offset {pos}");
        }
    }
}

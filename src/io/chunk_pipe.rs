//! Text handed from a producer on its own thread to a `BufRead` consumer, in chunks of
//! whole lines: lets the OBJ first pass and tobj's parse of its output run side by side
//! instead of one after the other (at 1M faces the first pass is 0.3–0.6 s of a 1.1–1.6 s
//! read, and it no longer keeps a second copy of the file in memory).
//!
//! Never deadlocks: the consumer's reader is dropped as soon as the consumer returns, so a
//! producer waiting on a full channel wakes with an error; from then on it drops what it
//! would send and runs to its end (its own result, e.g. a scan error, still counts).

use std::io::{BufRead, Read};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};

/// Bytes the producer collects before handing them over.
pub(crate) const CHUNK_BYTES: usize = 1 << 16;

/// Chunks in flight: enough to absorb the two sides' different paces.
const CHUNKS_IN_FLIGHT: usize = 8;

/// The producer's end.
pub(crate) struct ChunkSender {
    tx: Option<SyncSender<String>>,
}

impl ChunkSender {
    /// Hands over everything in `text` and leaves it empty (with room for the next chunk).
    /// Once the consumer has stopped, the text is dropped instead.
    pub(crate) fn send(&mut self, text: &mut String) {
        let chunk = std::mem::replace(text, String::with_capacity(CHUNK_BYTES + 256));
        if let Some(tx) = &self.tx {
            if tx.send(chunk).is_err() {
                self.tx = None;
            }
        }
    }
}

/// The consumer's end: `head`, then the chunks in the order they were sent, then EOF once
/// the producer has finished.
pub(crate) struct ChunkReader {
    current: String,
    pos: usize,
    rx: Receiver<String>,
}

impl BufRead for ChunkReader {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        while self.pos == self.current.len() {
            match self.rx.recv() {
                Ok(next) => (self.current, self.pos) = (next, 0),
                Err(_) => break, // the producer has finished: end of input
            }
        }
        Ok(&self.current.as_bytes()[self.pos..])
    }

    fn consume(&mut self, amount: usize) {
        self.pos = (self.pos + amount).min(self.current.len());
    }
}

impl Read for ChunkReader {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let available = self.fill_buf()?;
        let n = available.len().min(buf.len());
        buf[..n].copy_from_slice(&available[..n]);
        self.consume(n);
        Ok(n)
    }
}

/// Runs `produce` on a new thread while `consume` reads `head` and then what `produce`
/// sends; returns both results. `None` when no thread could be started (the caller then
/// does the work one step after the other). A panic on either side is resumed here.
pub(crate) fn pipe<RP: Send, RC>(
    head: String,
    produce: impl FnOnce(&mut ChunkSender) -> RP + Send,
    consume: impl FnOnce(&mut ChunkReader) -> RC,
) -> Option<(RP, RC)> {
    let (tx, rx) = sync_channel(CHUNKS_IN_FLIGHT);
    std::thread::scope(|scope| {
        let producer = std::thread::Builder::new()
            .name("weft-obj-scan".into())
            .spawn_scoped(scope, move || produce(&mut ChunkSender { tx: Some(tx) }))
            .ok()?;
        let consumed = consume(&mut ChunkReader {
            current: head,
            pos: 0,
            rx,
        });
        let produced = producer
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        Some((produced, consumed))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_consumer_reads_head_then_every_chunk_in_order() {
        let lines: Vec<String> = (0..50_000).map(|i| format!("line {i}\n")).collect();
        let (sent, read) = pipe(
            "head\n".to_string(),
            |sink| {
                let mut buf = String::new();
                for l in &lines {
                    buf.push_str(l);
                    if buf.len() >= CHUNK_BYTES {
                        sink.send(&mut buf);
                    }
                }
                sink.send(&mut buf);
                lines.len()
            },
            |reader| {
                let mut all = String::new();
                reader.read_to_string(&mut all).map(|_| all)
            },
        )
        .expect("a thread");
        assert_eq!(sent, 50_000);
        let expected = format!("head\n{}", lines.concat());
        assert_eq!(read.unwrap(), expected);
    }

    #[test]
    fn a_consumer_that_stops_early_does_not_block_the_producer() {
        let (produced, first) = pipe(
            String::new(),
            |sink| {
                // Far more than the channel holds: would block forever if nobody drained it.
                for i in 0..10 * CHUNKS_IN_FLIGHT {
                    sink.send(&mut format!("chunk {i}\n"));
                }
                "finished"
            },
            |reader| {
                let mut line = String::new();
                reader.read_line(&mut line).map(|_| line)
            },
        )
        .expect("a thread");
        assert_eq!(produced, "finished");
        assert_eq!(first.unwrap(), "chunk 0\n");
    }
}

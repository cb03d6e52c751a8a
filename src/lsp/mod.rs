//! The language server: `carvec lsp`.
//!
//! Split in two so the engine is tested without JSON-RPC:
//!
//! - the engine: [`analysis`] (one document version analysed by the compiler's own
//!   stages), [`position`] (byte offsets <-> UTF-16 positions), [`diagnostics`]
//!   (carvec diagnostics as LSP diagnostics);
//! - the protocol layer: [`server`] (lsp-server over stdio, document store, a worker
//!   thread where the latest version wins).

pub mod analysis;
pub mod position;

pub use analysis::{analyze, Analysis};
pub use position::LineIndex;

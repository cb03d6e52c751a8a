//! The dispatch table of document requests and the capabilities it implies.
//!
//! Each entry maps an LSP method to a handler `fn(&Analysis, params) -> result`; the
//! server finds the document, waits for its current analysis and calls the handler
//! (catching a panic). Parameters that do not deserialise are an `InvalidParams`
//! error. [`capabilities`] advertises exactly what the table holds, so a feature is
//! offered once it is wired here.

use super::Analysis;
use lsp_types::{
    PositionEncodingKind, SaveOptions, ServerCapabilities, TextDocumentSyncCapability,
    TextDocumentSyncKind, TextDocumentSyncOptions, TextDocumentSyncSaveOptions, Uri,
};
use serde_json::Value;

/// A document request handler: the analysis of the document's current version and the
/// request's parameters, to the result or an error message (sent as `InvalidParams`).
pub type Handler = fn(&Analysis, Value) -> Result<Value, String>;

/// The wired document requests.
pub const TABLE: &[(&str, Handler)] = &[];

/// The handler of `method`, if it is wired.
pub fn find(method: &str) -> Option<Handler> {
    TABLE.iter().find(|(m, _)| *m == method).map(|(_, h)| *h)
}

/// The document a request's parameters name (`textDocument.uri`).
pub fn document_of(params: &Value) -> Option<Uri> {
    let uri = params.get("textDocument")?.get("uri")?.as_str()?;
    uri.parse().ok()
}

/// Deserialises a request's parameters.
pub fn params<P: serde::de::DeserializeOwned>(v: Value) -> Result<P, String> {
    serde_json::from_value(v).map_err(|e| format!("invalid parameters: {e}"))
}

/// What the server offers: full text sync with save notifications, UTF-16 positions,
/// and the requests of [`TABLE`].
pub fn capabilities() -> ServerCapabilities {
    ServerCapabilities {
        position_encoding: Some(PositionEncodingKind::UTF16),
        text_document_sync: Some(TextDocumentSyncCapability::Options(
            TextDocumentSyncOptions {
                open_close: Some(true),
                change: Some(TextDocumentSyncKind::FULL),
                will_save: None,
                will_save_wait_until: None,
                save: Some(TextDocumentSyncSaveOptions::SaveOptions(SaveOptions {
                    include_text: Some(false),
                })),
            },
        )),
        ..Default::default()
    }
}

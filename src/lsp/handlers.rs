//! The dispatch table of document requests and the capabilities it implies.
//!
//! Each entry maps an LSP method to a handler `fn(&Analysis, params) -> result`; the
//! server finds the document, waits for its current analysis and calls the handler
//! (catching a panic). Parameters that do not deserialise are an `InvalidParams`
//! error. [`capabilities`] advertises exactly what the table holds, so a feature is
//! offered once it is wired here.

use super::features::{self, definition::Target, semantic, symbols::Symbol, Doc};
use super::position::LineIndex;
use super::uri::file_uri;
use super::Analysis;
use lsp_types::{
    CompletionOptions, CompletionParams, CompletionResponse, DocumentFormattingParams,
    DocumentRangeFormattingParams, DocumentSymbol, DocumentSymbolParams, DocumentSymbolResponse,
    GotoDefinitionParams, GotoDefinitionResponse, Hover, HoverContents, HoverParams,
    HoverProviderCapability, Location, MarkupContent, MarkupKind, OneOf, PositionEncodingKind,
    Range, SaveOptions, SemanticTokens, SemanticTokensFullOptions, SemanticTokensLegend,
    SemanticTokensOptions, SemanticTokensParams, SemanticTokensResult,
    SemanticTokensServerCapabilities, ServerCapabilities, TextDocumentPositionParams,
    TextDocumentSyncCapability, TextDocumentSyncKind, TextDocumentSyncOptions,
    TextDocumentSyncSaveOptions, TextEdit, Uri,
};
use serde_json::Value;

/// A document request handler: the analysis of the document's current version and the
/// request's parameters, to the result or an error message (sent as `InvalidParams`).
pub type Handler = fn(&Analysis, Value) -> Result<Value, String>;

/// The wired document requests.
pub const TABLE: &[(&str, Handler)] = &[
    ("textDocument/hover", hover),
    ("textDocument/definition", definition),
    ("textDocument/documentSymbol", document_symbol),
    ("textDocument/completion", completion),
    ("textDocument/semanticTokens/full", semantic_tokens),
    ("textDocument/formatting", formatting),
    ("textDocument/rangeFormatting", range_formatting),
];

/// Characters after which clients should ask for completion: `skill=`, `use "`,
/// a call's `(` and the `,` between its arguments.
pub const COMPLETION_TRIGGERS: &[&str] = &["=", "\"", "(", ","];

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

fn to_value(v: impl serde::Serialize) -> Result<Value, String> {
    serde_json::to_value(v).map_err(|e| e.to_string())
}

/// The byte offset of a request's position in the analysed text.
fn offset(a: &Analysis, p: &TextDocumentPositionParams) -> usize {
    a.line_index.offset(p.position)
}

fn hover(a: &Analysis, v: Value) -> Result<Value, String> {
    let p: HoverParams = params(v)?;
    let doc = Doc::new(a);
    let h = features::hover::hover(&doc, offset(a, &p.text_document_position_params));
    to_value(h.map(|h| Hover {
        contents: HoverContents::Markup(MarkupContent {
            kind: MarkupKind::Markdown,
            value: h.markdown,
        }),
        range: Some(a.line_index.range(h.range)),
    }))
}

fn definition(a: &Analysis, v: Value) -> Result<Value, String> {
    let p: GotoDefinitionParams = params(v)?;
    let at = &p.text_document_position_params;
    let doc = Doc::new(a);
    let Some(def) = features::definition::definition(&doc, offset(a, at)) else {
        return Ok(Value::Null);
    };
    let location = match def.target {
        Target::File { file, range } if file == a.file => Some(Location::new(
            at.text_document.uri.clone(),
            a.line_index.range(range),
        )),
        Target::File { file, range } => features::definition::file_path(a.sources(), file)
            .and_then(|path| {
                let text = &a.sources().get(file).text;
                let r = LineIndex::new(text).range(range);
                Some(Location::new(file_uri(&path)?, r))
            }),
        Target::Path(path) => {
            let path = path.canonicalize().unwrap_or(path);
            file_uri(&path).map(|uri| Location::new(uri, Range::default()))
        }
    };
    to_value(location.map(GotoDefinitionResponse::Scalar))
}

#[allow(deprecated)] // `DocumentSymbol::deprecated` must still be given
fn to_symbol(a: &Analysis, s: Symbol) -> DocumentSymbol {
    let range = a.line_index.range(s.range);
    let mut selection = a.line_index.range(s.selection);
    // The protocol wants the selection inside the range.
    if selection.start < range.start || selection.end > range.end {
        selection = range;
    }
    DocumentSymbol {
        name: if s.name.is_empty() {
            "?".into()
        } else {
            s.name
        },
        detail: s.detail,
        kind: s.kind,
        tags: None,
        deprecated: None,
        range,
        selection_range: selection,
        children: (!s.children.is_empty())
            .then(|| s.children.into_iter().map(|c| to_symbol(a, c)).collect()),
    }
}

fn document_symbol(a: &Analysis, v: Value) -> Result<Value, String> {
    let _: DocumentSymbolParams = params(v)?;
    let doc = Doc::new(a);
    let symbols = features::symbols::document_symbols(&doc);
    let nested = symbols.into_iter().map(|s| to_symbol(a, s)).collect();
    to_value(DocumentSymbolResponse::Nested(nested))
}

fn completion(a: &Analysis, v: Value) -> Result<Value, String> {
    let p: CompletionParams = params(v)?;
    let doc = Doc::new(a);
    let list = features::completion::completion_list(&doc, offset(a, &p.text_document_position));
    to_value(CompletionResponse::List(list))
}

fn semantic_tokens(a: &Analysis, v: Value) -> Result<Value, String> {
    let _: SemanticTokensParams = params(v)?;
    let doc = Doc::new(a);
    let toks = semantic::tokens(&doc);
    let data = semantic::encode(&a.text, &toks, |o| a.line_index.position(o));
    to_value(SemanticTokensResult::Tokens(SemanticTokens {
        result_id: None,
        data,
    }))
}

/// The formatter's edits as protocol values; `null` for a document with syntax errors.
fn to_text_edits(
    a: &Analysis,
    edits: Option<Vec<features::formatting::Edit>>,
) -> Result<Value, String> {
    let edits = edits.map(|es| {
        es.into_iter()
            .map(|e| TextEdit::new(a.line_index.range(e.range), e.text))
            .collect::<Vec<_>>()
    });
    to_value(edits)
}

fn formatting(a: &Analysis, v: Value) -> Result<Value, String> {
    let _: DocumentFormattingParams = params(v)?;
    to_text_edits(a, features::formatting::format_edits(&a.text))
}

fn range_formatting(a: &Analysis, v: Value) -> Result<Value, String> {
    let p: DocumentRangeFormattingParams = params(v)?;
    let (start, end) = (p.range.start.line as usize, p.range.end.line as usize);
    let lines = start..end.max(start);
    to_text_edits(a, features::formatting::range_edits(&a.text, lines))
}

/// What the server offers: full text sync with save notifications, UTF-16 positions,
/// and the requests of [`TABLE`].
pub fn capabilities() -> ServerCapabilities {
    ServerCapabilities {
        hover_provider: Some(HoverProviderCapability::Simple(true)),
        definition_provider: Some(OneOf::Left(true)),
        document_formatting_provider: Some(OneOf::Left(true)),
        document_range_formatting_provider: Some(OneOf::Left(true)),
        document_symbol_provider: Some(OneOf::Left(true)),
        completion_provider: Some(CompletionOptions {
            trigger_characters: Some(COMPLETION_TRIGGERS.iter().map(|c| c.to_string()).collect()),
            ..Default::default()
        }),
        semantic_tokens_provider: Some(SemanticTokensServerCapabilities::SemanticTokensOptions(
            SemanticTokensOptions {
                legend: SemanticTokensLegend {
                    token_types: semantic::TOKEN_TYPES.to_vec(),
                    token_modifiers: semantic::TOKEN_MODIFIERS.to_vec(),
                },
                full: Some(SemanticTokensFullOptions::Bool(true)),
                range: None,
                work_done_progress_options: Default::default(),
            },
        )),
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

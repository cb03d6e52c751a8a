// The carvec extension: starts `carvec lsp` for `.carve` files.
import { workspace, ExtensionContext } from "vscode";
import {
  LanguageClient,
  LanguageClientOptions,
  ServerOptions,
  TransportKind,
} from "vscode-languageclient/node";

let client: LanguageClient | undefined;

export function activate(context: ExtensionContext): void {
  const config = workspace.getConfiguration("carvec");
  const command = config.get<string>("path", "carvec");
  const motionCheck = config.get<string>("motionCheck", "change");
  const run = {
    command,
    args: ["lsp", "--motion-check", motionCheck],
    transport: TransportKind.stdio,
  };
  const serverOptions: ServerOptions = { run, debug: run };
  const clientOptions: LanguageClientOptions = {
    documentSelector: [
      { scheme: "file", language: "carve" },
      { scheme: "untitled", language: "carve" },
    ],
    synchronize: {
      fileEvents: workspace.createFileSystemWatcher("**/*.carve"),
    },
  };
  client = new LanguageClient("carvec", "carvec", serverOptions, clientOptions);
  context.subscriptions.push({ dispose: () => void client?.stop() });
  void client.start();
}

export function deactivate(): Thenable<void> | undefined {
  return client?.stop();
}

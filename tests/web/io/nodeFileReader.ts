/** GLTFExporter's binary path needs FileReader, which Node lacks (Node 20 has Blob): a minimal stand-in. */
class NodeFileReader {
  result: ArrayBuffer | string | null = null;
  onloadend: (() => void) | null = null;
  readAsArrayBuffer(blob: Blob): void {
    void blob.arrayBuffer().then((b) => {
      this.result = b;
      this.onloadend?.();
    });
  }
  readAsDataURL(blob: Blob): void {
    void blob.arrayBuffer().then((b) => {
      this.result = `data:${blob.type};base64,${Buffer.from(b).toString('base64')}`;
      this.onloadend?.();
    });
  }
}

export function installFileReader(): void {
  (globalThis as { FileReader?: unknown }).FileReader ??= NodeFileReader;
}

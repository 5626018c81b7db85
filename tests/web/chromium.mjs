// How the browser tests start Debian's Chromium (headless, no GPU: WebGL on
// SwiftShader; nothing that reaches the network).
export const CHROMIUM_PATH = '/usr/bin/chromium';
export const CHROMIUM_FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'];

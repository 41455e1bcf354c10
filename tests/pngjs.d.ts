// Types for pngjs (it ships none): the part the tests use.
declare module 'pngjs' {
  interface PNGOptions {
    width?: number;
    height?: number;
    bitDepth?: 8 | 16;
    colorType?: 0 | 2 | 4 | 6;
    inputColorType?: 0 | 2 | 4 | 6;
    inputHasAlpha?: boolean;
  }
  export class PNG {
    constructor(options?: PNGOptions);
    width: number;
    height: number;
    data: Buffer;
    static sync: {
      read(buffer: Buffer): { width: number; height: number; data: Buffer };
      write(png: PNG, options?: PNGOptions): Buffer;
    };
  }
}

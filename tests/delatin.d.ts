// Types for delatin (it ships none): the part the tests use.
declare module 'delatin' {
  export default class Delatin {
    constructor(data: ArrayLike<number>, width: number, height?: number);
    run(maxError?: number): void;
    coords: number[];
    triangles: number[];
    getMaxError(): number;
    getRMSD(): number;
  }
}

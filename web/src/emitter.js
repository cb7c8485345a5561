// The message-source interface of the page (bind.js): on(type, fn) and the handlers called in order,
// each one's exception logged without stopping the others. AheadClient and Replay both are one.
export class Emitter {
  constructor(label) {
    this.label = label;
    this.handlers = new Map();
  }

  /** on('welcome' | 'scene' | ... | 'state', fn): handlers get the parsed message (or the state). */
  on(type, fn) {
    if (!this.handlers.has(type)) this.handlers.set(type, []);
    this.handlers.get(type).push(fn);
    return this;
  }

  _emit(type, arg) {
    for (const fn of this.handlers.get(type) || []) {
      try {
        fn(arg);
      } catch (err) {
        console.error(`${this.label}: ${type} handler failed`, err);
      }
    }
  }
}

/**
 * The one playback clock every sample shares: time in seconds, speed, loop, play/pause, and the
 * fractional frame index the viewer interpolates at. Pure: advance it with real elapsed time.
 */
export class PlaybackClock {
  /** Seconds into the clip, in [0, duration]. */
  time = 0;
  playing = true;
  loop = true;
  /** Playback speed factor (0.25 to 2 in the UI). */
  speed = 1;
  private frameCount = 1;
  private fps = 20;

  /** Sets the clip shape; keeps the current time when it still lies inside the new clip. */
  setClip(frames: number, fps: number): void {
    this.frameCount = Math.max(1, Math.floor(frames));
    this.fps = fps > 0 ? fps : 20;
    if (this.time > this.duration) this.time = this.loop ? this.time % Math.max(this.duration, 1e-9) : this.duration;
  }

  get frames(): number {
    return this.frameCount;
  }

  /** Seconds from the first to the last frame. */
  get duration(): number {
    return (this.frameCount - 1) / this.fps;
  }

  /** Advances by `dtSeconds` of wall time (scaled by speed) when playing. */
  advance(dtSeconds: number): void {
    if (!this.playing || !(dtSeconds > 0)) return;
    const d = this.duration;
    if (d <= 0) return;
    let t = this.time + dtSeconds * this.speed;
    if (t > d) {
      if (this.loop) t %= d;
      else {
        t = d;
        this.playing = false;
      }
    }
    this.time = t;
  }

  /** Fractional frame index in [0, frames - 1]. */
  get frame(): number {
    return Math.min(this.frameCount - 1, Math.max(0, this.time * this.fps));
  }

  /** The nearest whole frame (what the readout shows). */
  get wholeFrame(): number {
    return Math.round(this.frame);
  }

  /** Jumps to a (whole or fractional) frame. */
  seek(frame: number): void {
    const f = Math.min(this.frameCount - 1, Math.max(0, Number.isFinite(frame) ? frame : 0));
    this.time = f / this.fps;
  }

  /** Steps whole frames (pauses, as every player does on a frame step); wraps when looping. */
  step(delta: number): void {
    this.playing = false;
    let f = this.wholeFrame + Math.round(delta);
    if (this.loop) f = ((f % this.frameCount) + this.frameCount) % this.frameCount;
    this.seek(f);
  }

  toggle(): void {
    if (!this.playing && !this.loop && this.time >= this.duration) this.time = 0; // replay from the start
    this.playing = !this.playing;
  }
}

/**
 * The playback bar under the view: play/pause, timeline scrubbing, frame and time readout,
 * speed (0.25x to 2x) and loop. Reads and drives the shared PlaybackClock.
 */
import type { PlaybackClock } from '../viewer/clock';
import { h, iconButton, ICONS } from './dom';
import type { StateStore } from './store';

const SPEEDS = [0.25, 0.5, 0.75, 1, 1.5, 2];

export class Playbar {
  readonly el: HTMLElement;
  private readonly play: HTMLButtonElement;
  private readonly timeline: HTMLInputElement;
  private readonly readout: HTMLElement;
  private lastPlaying: boolean | null = null;
  private scrubbing = false;

  constructor(
    private readonly clock: PlaybackClock,
    store: StateStore,
    private readonly fps: number,
  ) {
    this.play = iconButton('pause', 'Play / pause (space)', 'play-btn');
    this.play.dataset.control = 'play';
    this.play.addEventListener('click', () => this.clock.toggle());

    this.timeline = h('input', { type: 'range', class: 'range timeline', min: 0, max: 1, step: 1, value: 0, 'aria-label': 'Timeline (frame)', 'data-control': 'timeline' });
    this.timeline.addEventListener('pointerdown', () => (this.scrubbing = true));
    window.addEventListener('pointerup', () => (this.scrubbing = false));
    this.timeline.addEventListener('input', () => {
      this.clock.playing = false;
      this.clock.seek(Number(this.timeline.value));
    });

    this.readout = h('output', { class: 'readout mono', 'aria-live': 'off' });

    const speed = h('select', { class: 'select compact', 'aria-label': 'Playback speed', 'data-control': 'speed' });
    for (const s of SPEEDS) speed.append(h('option', { value: s }, `${s}×`));
    speed.addEventListener('change', () => store.set({ speed: Number(speed.value) }));

    const loop = iconButton('loop', 'Loop', 'loop-btn');
    loop.addEventListener('click', () => store.set({ loop: !store.get().loop }));

    store.subscribe((s) => {
      speed.value = String(s.speed);
      loop.setAttribute('aria-pressed', String(s.loop));
    });
    speed.value = String(store.get().speed);
    if (!SPEEDS.includes(store.get().speed)) speed.append(h('option', { value: store.get().speed }, `${store.get().speed}×`));
    speed.value = String(store.get().speed);
    loop.setAttribute('aria-pressed', String(store.get().loop));

    this.el = h('div', { class: 'playbar', role: 'toolbar', 'aria-label': 'Playback' }, this.play, this.timeline, this.readout, speed, loop);
  }

  /** Per animation frame: reflect the clock. */
  update(): void {
    const c = this.clock;
    if (this.lastPlaying !== c.playing) {
      this.lastPlaying = c.playing;
      this.play.innerHTML = c.playing ? ICONS.pause : ICONS.play;
      this.play.setAttribute('aria-label', c.playing ? 'Pause (space)' : 'Play (space)');
    }
    this.timeline.max = String(Math.max(1, c.frames - 1));
    if (!this.scrubbing) this.timeline.value = String(c.wholeFrame);
    const f = c.wholeFrame;
    this.readout.textContent = `${String(f + 1).padStart(3, '\u2007')} / ${c.frames}  ·  ${(f / this.fps).toFixed(2)} s`;
  }
}

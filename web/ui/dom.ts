/** Tiny DOM helpers for the studio's controls (no framework). */

type Attrs = Record<string, string | number | boolean | undefined>;
type Child = Node | string | null | undefined | false;

/** Creates an element: h('button', { class: 'x', type: 'button' }, 'Label'). */
export function h<K extends keyof HTMLElementTagNameMap>(tag: K, attrs: Attrs = {}, ...children: Child[]): HTMLElementTagNameMap[K] {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === false) continue;
    if (k === 'class') el.className = String(v);
    else if (k === 'text') el.textContent = String(v);
    else el.setAttribute(k, v === true ? '' : String(v));
  }
  for (const c of children) if (c !== null && c !== undefined && c !== false) el.append(c);
  return el;
}

let uid = 0;
/** A unique id for label/control pairs. */
export function nextId(prefix: string): string {
  uid += 1;
  return `${prefix}-${uid}`;
}

/** A labelled row: <div class="field"><label for=id>text <span class=hint/></label>control</div>. */
export function field(label: string, control: HTMLElement, hint?: HTMLElement): HTMLDivElement {
  if (!control.id) control.id = nextId('c');
  const lab = h('label', { for: control.id, class: 'field-label' }, h('span', {}, label), hint ?? null);
  return h('div', { class: 'field' }, lab, control);
}

export interface Option {
  readonly value: string;
  readonly label: string;
  readonly disabled?: boolean;
}

export interface OptionGroup {
  readonly label: string;
  readonly options: readonly Option[];
}

/** Fills a <select> with options and optional groups, keeping the current value when possible. */
export function fillSelect(select: HTMLSelectElement, items: readonly (Option | OptionGroup)[]): void {
  const current = select.value;
  select.replaceChildren();
  const add = (parent: HTMLElement, o: Option) => {
    const opt = h('option', { value: o.value, disabled: o.disabled }, o.label);
    parent.append(opt);
  };
  for (const item of items) {
    if ('options' in item) {
      const g = h('optgroup', { label: item.label });
      item.options.forEach((o) => add(g, o));
      select.append(g);
    } else add(select, item);
  }
  if (current) select.value = current;
}

/** A row of toggle buttons acting as a radio group (aria-pressed). */
export function segmented(name: string, options: readonly Option[], onPick: (value: string) => void): { el: HTMLDivElement; set(value: string): void } {
  const el = h('div', { class: 'segmented', role: 'group', 'aria-label': name });
  const buttons = options.map((o) => {
    const b = h('button', { type: 'button', class: 'seg', 'data-value': o.value, 'aria-pressed': 'false' }, o.label);
    b.addEventListener('click', () => onPick(o.value));
    el.append(b);
    return b;
  });
  return {
    el,
    set(value: string) {
      for (const b of buttons) b.setAttribute('aria-pressed', String(b.dataset.value === value));
    },
  };
}

/** A switch-like checkbox with its label. */
export function toggle(label: string, onChange: (on: boolean) => void): { el: HTMLLabelElement; input: HTMLInputElement } {
  const input = h('input', { type: 'checkbox', class: 'switch-input', role: 'switch' });
  input.addEventListener('change', () => onChange(input.checked));
  const el = h('label', { class: 'switch' }, input, h('span', { class: 'switch-track', 'aria-hidden': 'true' }), h('span', { class: 'switch-label' }, label));
  return { el, input };
}

/** A collapsible panel section. */
export function section(title: string, ...children: Child[]): HTMLElement {
  return h('section', { class: 'panel-section' }, h('h2', { class: 'section-title' }, title), ...children);
}

/** Inline SVG icons (no icon font, no network). */
export const ICONS = {
  dice: '<svg viewBox="0 0 24 24" aria-hidden="true"><rect x="3.5" y="3.5" width="17" height="17" rx="4" fill="none" stroke="currentColor" stroke-width="1.8"/><circle cx="8.5" cy="8.5" r="1.5" fill="currentColor"/><circle cx="15.5" cy="15.5" r="1.5" fill="currentColor"/><circle cx="15.5" cy="8.5" r="1.5" fill="currentColor"/><circle cx="8.5" cy="15.5" r="1.5" fill="currentColor"/><circle cx="12" cy="12" r="1.5" fill="currentColor"/></svg>',
  play: '<svg viewBox="0 0 24 24" aria-hidden="true"><path d="M8 5.5v13l10.5-6.5z" fill="currentColor"/></svg>',
  pause: '<svg viewBox="0 0 24 24" aria-hidden="true"><rect x="6.5" y="5.5" width="4" height="13" rx="1" fill="currentColor"/><rect x="13.5" y="5.5" width="4" height="13" rx="1" fill="currentColor"/></svg>',
  loop: '<svg viewBox="0 0 24 24" aria-hidden="true"><path d="M5 12a6 6 0 0 1 6-6h6m0 0-2.5-2.5M17 6l-2.5 2.5M19 12a6 6 0 0 1-6 6H7m0 0 2.5 2.5M7 18l2.5-2.5" fill="none" stroke="currentColor" stroke-width="1.8" stroke-linecap="round" stroke-linejoin="round"/></svg>',
  reset: '<svg viewBox="0 0 24 24" aria-hidden="true"><path d="M4.5 12a7.5 7.5 0 1 0 2.2-5.3M4.5 4.5v4h4" fill="none" stroke="currentColor" stroke-width="1.8" stroke-linecap="round" stroke-linejoin="round"/></svg>',
  info: '<svg viewBox="0 0 24 24" aria-hidden="true"><circle cx="12" cy="12" r="8.5" fill="none" stroke="currentColor" stroke-width="1.8"/><path d="M12 11v5.5M12 7.6v.1" stroke="currentColor" stroke-width="2" stroke-linecap="round"/></svg>',
  menu: '<svg viewBox="0 0 24 24" aria-hidden="true"><path d="M4 7h16M4 12h16M4 17h16" stroke="currentColor" stroke-width="1.8" stroke-linecap="round"/></svg>',
  download: '<svg viewBox="0 0 24 24" aria-hidden="true"><path d="M12 4v11m0 0-4-4m4 4 4-4M5 19h14" fill="none" stroke="currentColor" stroke-width="1.8" stroke-linecap="round" stroke-linejoin="round"/></svg>',
  link: '<svg viewBox="0 0 24 24" aria-hidden="true"><path d="M10 14a4 4 0 0 0 5.7 0l3-3a4 4 0 0 0-5.7-5.7l-1 1M14 10a4 4 0 0 0-5.7 0l-3 3a4 4 0 0 0 5.7 5.7l1-1" fill="none" stroke="currentColor" stroke-width="1.8" stroke-linecap="round"/></svg>',
} as const;

/** A button with an inline icon and an accessible label. */
export function iconButton(icon: keyof typeof ICONS, label: string, extraClass = ''): HTMLButtonElement {
  const b = h('button', { type: 'button', class: `icon-btn ${extraClass}`.trim(), 'aria-label': label, title: label });
  b.innerHTML = ICONS[icon];
  return b;
}

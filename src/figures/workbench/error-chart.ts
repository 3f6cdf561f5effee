/**
 * The workbench's chart: maximum error against triangle count, both on log scales, one series per
 * tessellation mode, plus a ring on the current result. SVG in the DOM, so it stays crisp on a
 * projector and screen readers get its summary. Each series has its own marker shape, line dash
 * and name in the legend: meaning never by colour alone.
 */
import type { ChartSeries, ErrorUnit, WorkbenchMode } from './workbench-protocol.ts';
import { PALETTE, cssColor } from '../../view/palette.ts';

const SVG = 'http://www.w3.org/2000/svg';
/**
 * The SVG's viewBox is its on-screen size in CSS pixels, never more, so its text is drawn at the
 * font size the stylesheet gives (at least 14 px) and is never scaled down. The margins around the
 * plot are in units of that font size, so tick labels and titles fit whatever it is.
 */
const MARGIN_EM = { left: 3.3, right: 1.4, top: 0.6, bottom: 1.5 };
/** Below this the plot would be too small to read: the chart says so instead of shrinking its text. */
const MIN_PLOT = { width: 120, height: 50 };

interface SeriesStyle {
  name: string;
  color: string;
  dash: string;
  marker: 'circle' | 'square' | 'triangle';
}

export const SERIES_STYLE: Readonly<Record<WorkbenchMode, SeriesStyle>> = {
  uniform: { name: 'Uniform', color: cssColor(PALETTE.blue), dash: '', marker: 'circle' },
  adaptive: { name: 'Adaptive', color: cssColor(PALETTE.vermillion), dash: '7 4', marker: 'square' },
  mixed: { name: 'Mixed', color: cssColor(PALETTE.green), dash: '2 3', marker: 'triangle' },
};

export interface CurrentPoint {
  mode: WorkbenchMode;
  triangles: number;
  maxError: number;
  /** The ring is drawn only when this matches the chart's unit (both change when pixels toggles). */
  unit: ErrorUnit;
}

export interface ErrorChart {
  readonly element: HTMLElement;
  /** Draws the sweeps; `current` is the result shown in the 3D view (ringed). */
  setData(series: readonly ChartSeries[], unit: ErrorUnit, current: CurrentPoint | null): void;
  setCurrent(current: CurrentPoint | null): void;
  /** While busy the status says so, with how far the sweep is (e.g. "5 of 14 points") when known. */
  setBusy(busy: boolean, progress?: string): void;
  dispose(): void;
}

function svgElement<K extends keyof SVGElementTagNameMap>(
  name: K,
  attributes: Record<string, string | number>,
): SVGElementTagNameMap[K] {
  const element = document.createElementNS(SVG, name);
  for (const [key, value] of Object.entries(attributes)) element.setAttribute(key, String(value));
  return element;
}

function markerAt(
  shape: SeriesStyle['marker'],
  x: number,
  y: number,
  r: number,
  attributes: Record<string, string | number>,
): SVGElement {
  switch (shape) {
    case 'circle':
      return svgElement('circle', { cx: x, cy: y, r, ...attributes });
    case 'square':
      return svgElement('rect', { x: x - r * 0.9, y: y - r * 0.9, width: r * 1.8, height: r * 1.8, ...attributes });
    case 'triangle':
      return svgElement('polygon', {
        points: `${x},${y - r * 1.15} ${x + r},${y + r * 0.7} ${x - r},${y + r * 0.7}`,
        ...attributes,
      });
  }
}

function formatCount(n: number): string {
  return n.toLocaleString('en-US');
}

export function formatError(value: number): string {
  if (value === 0) return '0';
  if (!Number.isFinite(value)) return String(value);
  return value >= 0.01 && value < 1000 ? value.toPrecision(3) : value.toExponential(2);
}

/**
 * The max error as the stats show it: under displacement the largest sampled error and the
 * certified bound on the error anywhere, "7.81e-3 ≤ 0.0137 (certified)"; otherwise the number alone.
 */
export function maxErrorText(maxError: number, bound: number): string {
  if (Number.isNaN(bound)) return formatError(maxError);
  return Number.isFinite(bound)
    ? `${formatError(maxError)} ≤ ${formatError(bound)} (certified)`
    : `${formatError(maxError)} (no finite bound this near the camera)`;
}

/** Tick labels at powers of ten: counts as 1, 10, 100, 1k … 1M; errors as 0.01 … 100 or 1e-5. */
function countLabel(exponent: number): string {
  return ['1', '10', '100', '1k', '10k', '100k', '1M', '10M'][exponent] ?? `1e${exponent}`;
}

function errorLabel(exponent: number): string {
  if (exponent >= 0 && exponent <= 3) return String(10 ** exponent);
  if (exponent < 0 && exponent >= -3) return String(10 ** exponent);
  return `1e${exponent}`;
}

function keySvg(draw: (svg: SVGSVGElement) => void): SVGSVGElement {
  const svg = svgElement('svg', { width: 24, height: 14, viewBox: '0 0 24 14', 'aria-hidden': 'true' });
  draw(svg);
  return svg;
}

/** A legend entry in words, with the series' line dash and marker shape. */
function legendEntry(style: SeriesStyle): HTMLElement {
  const entry = document.createElement('span');
  entry.className = 'chart-key';
  entry.append(
    keySvg((svg) => {
      svg.append(
        svgElement('line', {
          x1: 0,
          x2: 24,
          y1: 7,
          y2: 7,
          stroke: style.color,
          'stroke-width': 2.5,
          'stroke-dasharray': style.dash,
        }),
      );
      svg.append(markerAt(style.marker, 12, 7, 4.5, { fill: style.color }));
    }),
    style.name,
  );
  return entry;
}

const COMPUTING = 'Computing the chart…';

export function createErrorChart(parent: HTMLElement): ErrorChart {
  const figure = document.createElement('figure');
  figure.className = 'error-chart';
  const caption = document.createElement('figcaption');
  // The axes are named here, in the legend's line, so the plot keeps its height in a short panel.
  const axesTitle = document.createElement('span');
  axesTitle.className = 'chart-axes';
  caption.append(axesTitle);
  for (const mode of Object.keys(SERIES_STYLE) as WorkbenchMode[]) caption.append(legendEntry(SERIES_STYLE[mode]));
  const ringKey = document.createElement('span');
  ringKey.className = 'chart-key';
  ringKey.append(
    keySvg((svg) =>
      svg.append(svgElement('circle', { cx: 12, cy: 7, r: 5.5, fill: 'none', stroke: '#000', 'stroke-width': 1.8 })),
    ),
    'now',
  );
  caption.append(ringKey);
  const svg = svgElement('svg', { role: 'img', class: 'error-chart-plot' });
  const status = document.createElement('p');
  status.className = 'error-chart-status';
  status.setAttribute('aria-live', 'polite');
  figure.append(caption, svg, status);
  parent.append(figure);

  let drawnSeries: readonly ChartSeries[] = [];
  let lastUnit: ErrorUnit = 'world units';
  axesTitle.textContent = 'Max error ↑ against triangles →';
  let ringed: CurrentPoint | null = null;
  let chartWidth = 0;
  let chartHeight = 0;
  figure.dataset.chartState = 'busy';
  const resizer = new ResizeObserver(() => {
    const width = Math.max(1, Math.round(svg.clientWidth));
    const height = Math.max(1, Math.round(svg.clientHeight));
    if (width === chartWidth && height === chartHeight) return;
    chartWidth = width;
    chartHeight = height;
    svg.setAttribute('viewBox', `0 0 ${chartWidth} ${chartHeight}`);
    draw();
  });
  resizer.observe(svg);

  function draw(): void {
    svg.replaceChildren();
    // A point without a finite error (no size in pixels at the near plane) has no place on a log axis.
    const ringable = ringed && ringed.unit === lastUnit && Number.isFinite(ringed.maxError);
    const current = ringable ? ringed : null;
    const lastSeries = drawnSeries.map((s) => ({ ...s, points: s.points.filter((p) => Number.isFinite(p.maxError)) }));
    if (chartWidth === 0) return;
    const em = Number.parseFloat(getComputedStyle(svg).fontSize) || 14;
    const MARGIN = {
      left: MARGIN_EM.left * em,
      right: MARGIN_EM.right * em,
      top: MARGIN_EM.top * em,
      bottom: MARGIN_EM.bottom * em,
    };
    if (
      chartWidth - MARGIN.left - MARGIN.right < MIN_PLOT.width ||
      chartHeight - MARGIN.top - MARGIN.bottom < MIN_PLOT.height
    ) {
      svg.setAttribute('aria-label', 'The chart needs more room: make the window larger');
      return;
    }
    const points = lastSeries.flatMap((s) => s.points).concat(current ? [{ parameter: 0, ...current }] : []);
    const positive = points.filter((p) => p.maxError > 0 && Number.isFinite(p.maxError));
    if (positive.length === 0) {
      svg.setAttribute('aria-label', 'No chart yet');
      return;
    }
    // Log axes over whole decades that hold every point; a zero error sits on the bottom edge.
    const xs = points.map((p) => Math.log10(Math.max(1, p.triangles)));
    const ys = positive.map((p) => Math.log10(p.maxError));
    const x0 = Math.floor(Math.min(...xs)),
      x1 = Math.max(x0 + 1, Math.ceil(Math.max(...xs)));
    const y0 = Math.floor(Math.min(...ys)),
      y1 = Math.max(y0 + 1, Math.ceil(Math.max(...ys)));
    const plotW = chartWidth - MARGIN.left - MARGIN.right;
    const plotH = chartHeight - MARGIN.top - MARGIN.bottom;
    const px = (triangles: number): number =>
      MARGIN.left + ((Math.log10(Math.max(1, triangles)) - x0) / (x1 - x0)) * plotW;
    const py = (error: number): number =>
      error > 0 ? MARGIN.top + (1 - (Math.log10(error) - y0) / (y1 - y0)) * plotH : MARGIN.top + plotH;

    const axes = svgElement('g', { class: 'axes', 'aria-hidden': 'true' });
    axes.append(
      svgElement('rect', { x: MARGIN.left, y: MARGIN.top, width: plotW, height: plotH, fill: 'none', stroke: '#888' }),
    );
    const xLabelEvery = Math.max(1, Math.ceil((2.6 * em) / (plotW / (x1 - x0))));
    for (let e = x0; e <= x1; e++) {
      const x = px(10 ** e);
      axes.append(svgElement('line', { x1: x, x2: x, y1: MARGIN.top, y2: MARGIN.top + plotH, stroke: '#ddd' }));
      if ((e - x0) % xLabelEvery !== 0) continue;
      // The first and last labels start and end at the plot's edges: the first keeps clear of the
      // bottom error label in the corner, the last stays inside the figure.
      const anchor = e === x0 ? 'start' : e === x1 ? 'end' : 'middle';
      const label = svgElement('text', { x, y: MARGIN.top + plotH + 1.15 * em, 'text-anchor': anchor });
      label.textContent = countLabel(e);
      axes.append(label);
    }
    // Label every decade that has room for a line of text (grid lines stay on every decade).
    const yLabelEvery = Math.max(1, Math.ceil((1.2 * em) / (plotH / (y1 - y0))));
    for (let e = y0; e <= y1; e++) {
      const y = py(10 ** e);
      axes.append(svgElement('line', { x1: MARGIN.left, x2: MARGIN.left + plotW, y1: y, y2: y, stroke: '#ddd' }));
      if ((y1 - e) % yLabelEvery !== 0) continue;
      const label = svgElement('text', { x: MARGIN.left - 0.4 * em, y: y + 0.35 * em, 'text-anchor': 'end' });
      label.textContent = errorLabel(e);
      axes.append(label);
    }
    svg.append(axes);

    const summary: string[] = [];
    for (const series of lastSeries) {
      const style = SERIES_STYLE[series.mode];
      const group = svgElement('g', { 'data-series': series.mode, 'data-points': series.points.length });
      const path = series.points
        .map((p, k) => `${k === 0 ? 'M' : 'L'}${px(p.triangles).toFixed(1)},${py(p.maxError).toFixed(1)}`)
        .join(' ');
      if (series.points.length > 1) {
        group.append(
          svgElement('path', {
            d: path,
            fill: 'none',
            stroke: style.color,
            'stroke-width': 2.5,
            'stroke-dasharray': style.dash,
          }),
        );
      }
      for (const p of series.points) {
        const marker = markerAt(style.marker, px(p.triangles), py(p.maxError), 5, {
          fill: style.color,
          stroke: '#fff',
          'stroke-width': 1,
        });
        const title = svgElement('title', {});
        title.textContent = `${style.name}, ${series.parameterName} ${formatError(p.parameter)}: ${formatCount(p.triangles)} triangles, max error ${formatError(p.maxError)}`;
        marker.append(title);
        group.append(marker);
      }
      svg.append(group);
      const range =
        series.points.length > 0
          ? `${series.points.length} points from ${formatCount(series.points[0]!.triangles)} triangles at error ${formatError(series.points[0]!.maxError)} to ${formatCount(series.points.at(-1)!.triangles)} at ${formatError(series.points.at(-1)!.maxError)}`
          : `no points${series.note ? ` (${series.note})` : ''}`;
      summary.push(`${style.name}: ${range}`);
    }
    if (current) {
      const ring = svgElement('circle', {
        cx: px(current.triangles),
        cy: py(current.maxError),
        r: 10,
        fill: 'none',
        stroke: '#000',
        'stroke-width': 2,
        'data-current': current.mode,
      });
      const label = svgElement('text', {
        x: px(current.triangles) + 13,
        y: py(current.maxError) - 8,
        class: 'current-label',
      });
      label.textContent = 'now';
      svg.append(ring, label);
    }
    svg.setAttribute('aria-label', `Chart of max error (${lastUnit}) against triangles. ${summary.join('. ')}.`);
  }

  return {
    element: figure,
    setData(series, unit, now) {
      drawnSeries = series;
      lastUnit = unit;
      axesTitle.textContent = `Max error${unit === 'pixels' ? ' (pixels)' : ''} ↑ against triangles →`;
      ringed = now;
      const notes = series.filter((s) => s.note).map((s) => `${SERIES_STYLE[s.mode].name}: ${s.note}`);
      status.textContent = notes.join(' ');
      draw();
    },
    setCurrent(now) {
      ringed = now;
      draw();
    },
    setBusy(busy, progress) {
      figure.dataset.chartState = busy ? 'busy' : 'done';
      figure.classList.toggle('is-busy', busy);
      if (busy) status.textContent = progress ? `${COMPUTING} ${progress}` : COMPUTING;
      else if (status.textContent.startsWith(COMPUTING)) status.textContent = '';
    },
    dispose() {
      resizer.disconnect();
    },
  };
}

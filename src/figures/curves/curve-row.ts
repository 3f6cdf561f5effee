/** One row of settings or live numbers under a curve figure (styled `.curve-stats`), appended to `parent`. */
export function addCurveRow(parent: HTMLElement): HTMLDivElement {
  const row = document.createElement('div');
  row.className = 'curve-stats';
  parent.append(row);
  return row;
}

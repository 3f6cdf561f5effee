/**
 * The model menu of the figures that tessellate a whole model (cracks, mixed): one patch or the
 * teapot. The names come from each figure's catalog entry; only their wording lives here.
 */
import { addChoice } from '../shared/controls.ts';

export type WholeModel = 'bump' | 'teapot';

const MODEL_TEXT: Readonly<Record<WholeModel, string>> = {
  bump: 'one patch (bump)',
  teapot: 'the teapot (32 patches)',
};

export function addModelChoice<M extends WholeModel>(
  parent: HTMLElement,
  spec: { readonly values: readonly M[] },
  value: M,
  onChange: (model: M) => void,
  signal: AbortSignal,
): HTMLSelectElement {
  return addChoice(parent, 'Model', spec, (model) => MODEL_TEXT[model], value, onChange, signal);
}

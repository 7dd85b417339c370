// Writes that touch the DOM only when the value changes: the episode page updates its panels up
// to once per frame, and an unchanged text written again still costs the browser a style and
// layout pass.
export function setText(node: HTMLElement, text: string): void {
  if (node.textContent !== text) node.textContent = text;
}

export function setData(node: HTMLElement, key: string, value: string): void {
  if (node.dataset[key] !== value) node.dataset[key] = value;
}

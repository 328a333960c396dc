// The Compare tab.

export async function mount(panel) {
  panel.innerHTML = '<h2>Compare</h2>';
}

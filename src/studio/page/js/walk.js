// The Walk tab.

export async function mount(panel) {
  panel.innerHTML = '<h2>Walk</h2>';
}

// The Tune tab.

export async function mount(panel) {
  panel.innerHTML = '<h2>Tune</h2>';
}

// The Robot tab.

export async function mount(panel) {
  panel.innerHTML = '<h2>Robot</h2>';
}

// The message line under the header: the server's own error text, or a note.

/// Shows `text` (kind 'error' or 'info'); '' hides it.
export function showMessage(text, kind = 'error') {
  const box = document.getElementById('message');
  box.textContent = text;
  box.className = kind === 'info' ? 'info' : '';
  box.hidden = !text;
}

// The studio's JSON API (docs/studio.md) from the page: the token travels in the cookie that
// GET /?token= set, so these are plain same-origin requests. Every refusal is thrown as an
// ApiError carrying the server's own {"error": MESSAGE} text, the HTTP status and the whole
// answer (body: e.g. the Robot tab's {"error", "field"}; null when it was no JSON).

export class ApiError extends Error {
  constructor(status, message, body = null) {
    super(message);
    this.status = status;
    this.body = body;
  }
}

async function request(method, url, body, contentType) {
  const init = { method, headers: {} };
  if (body !== undefined) {
    init.body = body;
    init.headers['Content-Type'] = contentType;
  }
  const response = await fetch(url, init);
  const text = await response.text();
  let json = null;
  try { json = text ? JSON.parse(text) : null; } catch (e) { json = null; }
  if (!response.ok) {
    const message = json && typeof json.error === 'string' ? json.error : `HTTP ${response.status}`;
    throw new ApiError(response.status, message, json);
  }
  return json;
}

export const getJson = (url) => request('GET', url);
export const postJson = (url, body) => request('POST', url, JSON.stringify(body), 'application/json');
export const putText = (url, text) => request('PUT', url, text, 'text/plain; charset=utf-8');
export const deleteJson = (url) => request('DELETE', url);

/// url + '?' + the query, every value encoded.
export function withQuery(url, query) {
  const parts = Object.entries(query)
    .filter(([, v]) => v !== undefined && v !== null)
    .map(([k, v]) => `${encodeURIComponent(k)}=${encodeURIComponent(v)}`);
  return parts.length ? `${url}?${parts.join('&')}` : url;
}

// Every figure of an article opens at full size on click: an image that is not already a link
// is wrapped in one to its own file.
document.addEventListener("DOMContentLoaded", () => {
  document.querySelectorAll(".bd-article img").forEach((img) => {
    if (img.closest("a")) return;
    const link = document.createElement("a");
    link.href = img.currentSrc || img.src;
    link.title = "open the figure at full size";
    img.parentNode.insertBefore(link, img);
    link.appendChild(img);
  });
});
